"""What every world shares: egocentric perception, actuation noise, the grip rule.

A world keeps its entities in a world frame (x ahead at the robot's start, y
to the left); these pure functions turn a position into the percepts the
agent sees (``^distance`` in units and ``^angle`` in degrees, + to the left,
with seeded Gaussian noise), scale a control value by actuation noise, and
apply the rover domain's grip process; `Contacts` counts contact episodes.
The built-in world and the ir-sim adapter both use them, so the two perceive
and act alike.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Set
from dataclasses import dataclass

from pugu.lang.syntax import Value
from pugu.mind.beliefs import Percept
from pugu.perturb import actuated as perturbed
from pugu.perturb import wrapped
from pugu.world.noise import Noise

REACH = 0.25
"""How far beyond the robot's radius a sensor can be grasped (grip process)."""


def number(value: Value | None) -> float:
    """A numeric attribute value as a float; 0 for anything else."""
    return float(value) if isinstance(value, int | float) else 0.0


def wrap(angle: float) -> float:
    """An angle brought into (-180, 180] (`pugu.perturb.wrapped`)."""
    return wrapped(angle)


def radius_of(attrs: Mapping[str, Value]) -> float:
    """An entity's ``^radius``, 0 if it has none."""
    value = attrs.get("radius", 0.0)
    return float(value) if isinstance(value, int | float) else 0.0


def is_held(attrs: Mapping[str, Value]) -> bool:
    """Whether an entity is carried: its ``^held`` is at least 0.5."""
    value = attrs.get("held", 0.0)
    return isinstance(value, int | float) and value >= 0.5


def placed(percept: Percept) -> tuple[float, float, dict[str, Value]]:
    """A percept's world position (robot at the origin, heading 0) and other attrs.

    Args:
        percept: An entity as the scenario gives it, egocentric.

    Returns:
        ``(x, y, attrs)``: the position its ``^distance`` and ``^angle`` name,
        and its attributes without those two.
    """
    attrs = dict(percept.attrs)
    distance = number(attrs.pop("distance", 0.0))
    angle = math.radians(number(attrs.pop("angle", 0.0)))
    return distance * math.cos(angle), distance * math.sin(angle), attrs


def perceive(
    kind: str,
    ident: str,
    attrs: Mapping[str, Value],
    offset: tuple[float, float],
    heading: float,
    noise: Noise | None,
    rng: random.Random,
) -> Percept:
    """An entity as the robot perceives it, egocentric and possibly noisy.

    Args:
        kind: The entity's type (``object``, ``sensor``, ...).
        ident: Its ``^id``.
        attrs: Its attributes other than distance and angle.
        offset: Its position minus the robot's, in the world frame.
        heading: The robot's heading in degrees.
        noise: The perception noise to add; None for the exact percept.
        rng: The seeded generator noise is drawn from (distance, then angle).

    Returns:
        The percept with ``^distance`` and ``^angle``; a held entity, or one
        at the robot's centre, is at distance 0 and angle 0, without noise.
    """
    dx, dy = offset
    distance = math.hypot(dx, dy)
    angle = wrap(math.degrees(math.atan2(dy, dx)) - heading)
    if is_held(attrs) or distance < 1e-9:
        distance, angle = 0.0, 0.0
    elif noise is not None:
        distance = max(0.0, distance + rng.gauss(0.0, noise.dist))
        angle = wrap(angle + rng.gauss(0.0, noise.angle))
    values = dict(attrs)
    values.update(distance=distance, angle=angle)
    return Percept.make(kind, ident, values)


def actuated(value: float, noise: Noise, rng: random.Random) -> float:
    """A control value as executed: scaled by ``1 + N(0, noise.act)``.

    No number is drawn when there is no actuation noise or the value is 0
    (`pugu.perturb.actuated`).
    """
    return perturbed(value, noise.act, rng)


def gripped(held: float, rate: float, distance: float, reach: float) -> float | None:
    """The new ``^held`` after one cycle of ``^grip-rate``, None if unchanged.

    Args:
        held: The current ``^held``.
        rate: The grip rate sent: + grasps, - releases.
        distance: Centre distance between the robot and the entity.
        reach: How far the robot can grasp (its radius plus `REACH`).

    Returns:
        ``held + max(-held, min(1 - held, rate))`` (the grip process), when
        releasing or within reach; None otherwise.
    """
    if rate < 0.0 or distance <= reach:
        return held + max(-held, min(1.0 - held, rate))
    return None


@dataclass(slots=True)
class Contacts:
    """Contact episodes with obstacles: one touching now, not just before, counts."""

    touching: frozenset[str] = frozenset()
    episodes: int = 0

    def update(self, now: Set[str]) -> None:
        """Note the obstacles touching now; count those newly touching."""
        self.episodes += len(now - self.touching)
        self.touching = frozenset(now)
