"""The ir-sim side of the ir-sim world: loading the package and building its scene.

Units: one pugu unit is one metre and one pugu cycle is one ir-sim step of
`STEP_TIME` (1 s), so a ``^move-rate`` of 0.5 units a cycle is a linear
velocity of 0.5 m/s and a ``^turn-rate`` of 15 degrees a cycle an angular
velocity of 0.2618 rad/s. The robot's velocity limits are its control caps
widened by `HEADROOM` (so actuation noise on a saturated command is not cut
off), and its acceleration limits allow a change across the whole velocity
range within one step, so they never bind. The world runs in ir-sim's
``unobstructed`` collision mode: a contact is recorded in the robot's
collision status, and nothing is stopped or pushed.
"""

from __future__ import annotations

import contextlib
import importlib
import io
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from types import ModuleType
from typing import Any

from pugu.errors import PugError
from pugu.kb.load import Problem
from pugu.lang.syntax import Value
from pugu.world.percepts import radius_of

STEP_TIME = 1.0
"""Seconds of ir-sim time in one pugu cycle."""

HEADROOM = 0.1
"""How far (a fraction of the larger cap) the velocity limits exceed the caps."""

COLLISION_MODE = "unobstructed"
"""ir-sim's collision mode: contacts are recorded, no object is stopped."""

SMALLEST_RADIUS = 1e-3
"""The radius given to ir-sim for an entity with no (or a zero) ``^radius``."""

MISSING = "ir-sim is not installed: pip install 'pugu[sim]'"


def load_irsim() -> ModuleType:
    """The ``irsim`` module, imported quietly and without changing the backend.

    ir-sim picks a matplotlib backend and prints each one it fails to load
    when it is imported; the printing is swallowed and the previous backend
    restored, so a headless ``--json`` run stays clean.

    Raises:
        PugError: When ir-sim (or one of its dependencies) is not installed.
    """
    import matplotlib

    backend = matplotlib.get_backend()
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            module = importlib.import_module("irsim")
    except ModuleNotFoundError as error:
        detail = "" if error.name == "irsim" else f" (no module named {error.name!r})"
        raise PugError(MISSING + detail) from None
    if matplotlib.get_backend() != backend:
        matplotlib.use(backend)
    return module


@dataclass(frozen=True, slots=True)
class Limits:
    """The robot's limits in ir-sim units: ``(linear m/s, angular rad/s)`` pairs."""

    vel_min: tuple[float, float]
    vel_max: tuple[float, float]
    acce: tuple[float, float]


def robot_limits(problem: Problem) -> Limits:
    """Velocity and acceleration limits that fit the robot's control caps.

    A missing cap gives the range (0, 0): that attribute is never sent.
    """
    caps = {spec.attr: (spec.low, spec.high) for spec in problem.controls}
    low_v, high_v = _widened(caps.get("move-rate", (0.0, 0.0)), 1.0)
    low_w, high_w = _widened(caps.get("turn-rate", (0.0, 0.0)), math.radians(1.0))
    return Limits(
        vel_min=(low_v, low_w),
        vel_max=(high_v, high_w),
        acce=(
            2.0 * (high_v - low_v) / STEP_TIME,
            2.0 * (high_w - low_w) / STEP_TIME,
        ),
    )


def _widened(cap: tuple[float, float], unit: float) -> tuple[float, float]:
    """A per-cycle cap as a per-second range in ir-sim units, with headroom."""
    low, high = cap[0] * unit / STEP_TIME, cap[1] * unit / STEP_TIME
    extra = HEADROOM * max(abs(low), abs(high))
    return low - extra, high + extra


@dataclass(frozen=True, slots=True)
class Spec:
    """One non-robot entity as ir-sim is told about it."""

    name: str
    x: float
    y: float
    radius: float
    colliding: bool


def entity_spec(ident: str, x: float, y: float, attrs: dict[str, Value]) -> Spec:
    """An entity's ir-sim object: only ``^type obstacle`` takes part in collisions."""
    return Spec(ident, x, y, radius_of(attrs), attrs.get("type") == "obstacle")


def obstacle_config(spec: Spec) -> dict[str, Any]:
    """The keyword arguments of an ir-sim obstacle for `spec`.

    Every non-robot entity is a static circle; the ones that must not count
    as obstacles (targets, deposit sites, carried sensors) are
    ``unobstructed``, so they are left out of every collision test.
    """
    return {
        "name": spec.name,
        "shape": {"name": "circle", "radius": max(spec.radius, SMALLEST_RADIUS)},
        "state": [spec.x, spec.y, 0.0],
        "static": True,
        "unobstructed": not spec.colliding,
    }


def world_config(
    robot: tuple[str, float],
    limits: Limits,
    specs: Sequence[Spec],
    extra: Iterable[tuple[float, float]] = (),
) -> dict[str, Any]:
    """The ir-sim YAML configuration of a scene, as a dictionary.

    Args:
        robot: The robot's name and radius; it starts at the origin, heading 0.
        limits: Its velocity and acceleration limits.
        specs: The other entities.
        extra: More points the world's bounds must hold (surprises).

    Returns:
        The ``world``, ``robot`` and ``obstacle`` blocks.
    """
    points = [(0.0, 0.0), *((s.x, s.y) for s in specs), *extra]
    low_x = min(x for x, _ in points) - 1.0
    low_y = min(y for _, y in points) - 1.0
    high_x = max(x for x, _ in points) + 1.0
    high_y = max(y for _, y in points) + 1.0
    world = {
        "width": high_x - low_x,
        "height": high_y - low_y,
        "offset": [low_x, low_y],
        "step_time": STEP_TIME,
        "collision_mode": COLLISION_MODE,
        "control_mode": "auto",
    }
    ident, radius = robot
    body = {
        "name": ident,
        "kinematics": {"name": "diff"},
        "shape": {"name": "circle", "radius": max(radius, SMALLEST_RADIUS)},
        "state": [0.0, 0.0, 0.0],
        "vel_min": list(limits.vel_min),
        "vel_max": list(limits.vel_max),
        "acce": list(limits.acce),
    }
    return {
        "world": world,
        "robot": [body],
        "obstacle": [obstacle_config(s) for s in specs],
    }
