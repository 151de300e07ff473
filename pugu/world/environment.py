"""The environment interface (issue 8): what execution needs from a world.

Each cycle a world gives percepts -- typed entities with attributes,
egocentric as in the paper (``^distance`` and ``^angle`` from the robot,
angle + to the left) -- and takes values for the control attributes. It
counts collisions and reports its true, noise-free state for evaluation:
`truth()`, the rover's planar pose and discs, and (issue 18, additive) a
world may also give `true_state()`, every entity with its attributes, as the
agent would perceive them without noise -- the built-in, ir-sim and
knowledge worlds all do; execution counts violations on it
(`StatefulEnvironment`, `true_state_of`).
Any robot or simulator can be connected by an adapter with these methods
(see docs/execution.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

from pugu.mind.state import Percepts
from pugu.processing import EntityAttr


@dataclass(frozen=True, slots=True)
class Place:
    """An entity's true position in the world frame (x ahead at the start, y left)."""

    ident: str
    x: float
    y: float
    radius: float


@dataclass(frozen=True, slots=True)
class Truth:
    """The world's true state: the robot's pose and every entity's place."""

    x: float
    y: float
    heading: float
    places: tuple[Place, ...]


class Environment(Protocol):
    """A world an agent perceives and acts in, one cycle at a time."""

    def percepts(self) -> Percepts:
        """What the agent perceives now (possibly noisy)."""
        ...

    def act(self, controls: Mapping[EntityAttr, float]) -> None:
        """Apply one cycle of control values (already capped) and advance."""
        ...

    @property
    def collisions(self) -> int:
        """The number of contact episodes with obstacles so far."""
        ...

    def truth(self) -> Truth:
        """The true state, for evaluation and pictures."""
        ...


class StatefulEnvironment(Environment, Protocol):
    """An environment that also gives its general true state."""

    def true_state(self) -> Percepts:
        """Every entity with its true attributes (no noise)."""
        ...


def true_state_of(world: Environment) -> Percepts | None:
    """`world`'s general true state, or None when it gives none."""
    method = getattr(world, "true_state", None)
    return method() if callable(method) else None
