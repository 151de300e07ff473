"""The world and beliefs of the tuned hand-written rover (`benchmarks.by_hand_tuned`).

The same equations as `benchmarks.by_hand` (the reference of the tuning,
kept unchanged), with the same floating-point operations in the same order,
so that the results equal pugu's value for value, but written as a good
Python programmer would:

* entities are slotted objects read as attributes, made once per run
  (`World.of`); objects are listed by type once, not compared each step;
* the id pairs of beliefs are made once per run (`beliefs`), or once per
  pair of entities for a one-off closure (`closure`), and a belief is one
  ``(veracity, value)`` tuple in its predicate's table (`Frame`), not a key
  tuple and an attribute dictionary;
* the arithmetic is inline, not one helper call per operation; a clamp is
  left out where its branch cannot be taken.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import asin, cos, degrees, radians, sqrt

from pugu.mind.state import Percepts

Pair = tuple[str, ...]
Table = dict[Pair, tuple[float, ...]]
"""One predicate's beliefs: ``(veracity, value)`` by ids (``(veracity,)`` for
robot-grasping, which has no attribute)."""

Pairs = tuple[list[list[Pair]], list[list[Pair]], list[list[Pair]]]
"""Id pairs: robot and object (per robot, per object), robot and sensor,
sensor and target."""


LOOK_AHEAD = 3.0
AVOID_MARGIN = 0.1
AVOID_GAIN = 90.0
SATISFIED = 0.99
STILL = 1e-12


class Robot:
    """A robot: radius, control rates and this step's control sums."""

    __slots__ = ("ident", "radius", "reach", "move_rate", "turn_rate", "move", "turn")

    def __init__(self, ident: str, values: dict[str, object]) -> None:
        self.ident = ident
        self.radius = float(values["radius"])  # type: ignore[arg-type]
        self.reach = self.radius + 0.25
        self.move_rate = float(values.get("move-rate", 0.0))  # type: ignore[arg-type]
        self.turn_rate = float(values.get("turn-rate", 0.0))  # type: ignore[arg-type]
        self.move = 0.0
        self.turn = 0.0


class Body:
    """An object (a target or an obstacle) or a sensor, seen from the robot."""

    __slots__ = (
        "ident",
        "kind",
        "distance",
        "angle",
        "radius",
        "held",
        "grip_rate",
        "grip",
        "dd",
        "da",
        "dh",
    )

    def __init__(self, ident: str, values: dict[str, object]) -> None:
        self.ident = ident
        self.kind = str(values.get("type", "sensor"))
        self.distance = float(values["distance"])  # type: ignore[arg-type]
        self.angle = float(values["angle"])  # type: ignore[arg-type]
        self.radius = float(values["radius"])  # type: ignore[arg-type]
        self.held = float(values.get("held", 0.0))  # type: ignore[arg-type]
        self.grip_rate = float(values.get("grip-rate", 0.0))  # type: ignore[arg-type]
        self.grip = 0.0
        self.dd = self.da = self.dh = 0.0


@dataclass(slots=True)
class World:
    """Entities sorted by id, with the id pairs the concepts need, made once."""

    robots: list[Robot]
    objects: list[Body]
    sensors: list[Body]
    targets: list[Body]
    obstacles: list[Body]
    pairs: Pairs = ([], [], [])  # made by `of`

    @staticmethod
    def of(percepts: Percepts) -> World:
        """The world a pugu percept set describes."""

        def things(kind: str) -> list[tuple[str, dict[str, object]]]:
            return [(p.ident, dict(p.attrs)) for p in percepts.of_kind(kind)]

        robots = [Robot(i, v) for i, v in things("robot")]
        objects = [Body(i, v) for i, v in things("object")]
        sensors = [Body(i, v) for i, v in things("sensor")]
        targets = [b for b in objects if b.kind == "target"]
        obstacles = [b for b in objects if b.kind == "obstacle"]
        world = World(robots, objects, sensors, targets, obstacles)
        world.pairs = _pairs(world)
        return world

    def values(self) -> dict[tuple[str, str], dict[str, object]]:
        """Every entity's attributes, as a pugu percept set holds them."""
        found: dict[tuple[str, str], dict[str, object]] = {}
        for r in self.robots:
            found[("robot", r.ident)] = {
                "move-rate": r.move_rate,
                "radius": r.radius,
                "turn-rate": r.turn_rate,
            }
        for b in self.objects:
            found[("object", b.ident)] = {
                "angle": b.angle,
                "distance": b.distance,
                "radius": b.radius,
                "type": b.kind,
            }
        for s in self.sensors:
            found[("sensor", s.ident)] = {
                "angle": s.angle,
                "distance": s.distance,
                "grip-rate": s.grip_rate,
                "held": s.held,
                "radius": s.radius,
            }
        return found


Frame = tuple[Table, Table, Table, Table, Table, Table]
"""The beliefs of one state, one table per predicate, in the order of
`PREDICATES` (a plain tuple: a named tuple costs a Python call per state)."""
AT, OBLIQUE, FACING, GRASPING, SENSOR_AT, APPROACHING = range(6)

PREDICATES = {
    "robot-at": AT,
    "robot-oblique": OBLIQUE,
    "robot-facing": FACING,
    "robot-grasping": GRASPING,
    "sensor-at": SENSOR_AT,
    "approaching": APPROACHING,
}
"""A predicate's position in a `Frame`."""
ATTRIBUTES = ("distance", "angle", "angle", None, "distance", "angle")
"""The attribute each predicate's value is, by position (None: no value)."""


def _object_tables(
    robot: Robot, objects: list[Body], pairs: list[Pair], f: Frame, facings: bool
) -> None:
    """robot-at, robot-oblique, robot-facing (if `facings`) and approaching."""
    at, oblique, facing, approaching = f[AT], f[OBLIQUE], f[FACING], f[APPROACHING]
    rr = robot.radius
    for body, pair in zip(objects, pairs, strict=False):
        d, a, radius = body.distance, body.angle, body.radius
        b = d - (rr + radius)
        if b < 10.0:  # (10 - b) / 10 > 0 below, 0 above (as by_hand's clamp)
            v = 1.0 if b == 0.0 else (10.0 - b) / 10.0
            at[pair] = (v if v < 1.0 else 1.0, d)
        if a > 45.0:
            v = 1.0 - (a - 45.0) / 135.0
        elif a < -45.0:
            v = 1.0 - (a + 45.0) / -135.0
        else:
            v = 1.0
        if v > 0.0:
            oblique[pair] = (v if v < 1.0 else 1.0, a)
        size = abs(a)
        if facings:
            v = 1.0 - size / 180.0
            if v > 0.0:
                facing[pair] = (v if v < 1.0 else 1.0, a)
        if size < 90.0 and d < LOOK_AHEAD and body.kind == "obstacle":
            c = rr + radius + AVOID_MARGIN
            half = 90.0 if d <= c else degrees(asin(c / d))
            if size < half:
                v = min(a + half, half - a) / 90.0
                if v > 0.0:
                    approaching[pair] = (v if v < 1.0 else 1.0, a)


def _sensor_tables(
    world: World,
    grasp_pairs: list[list[Pair]],
    sensor_pairs: list[list[Pair]],
    f: Frame,
) -> None:
    """robot-grasping, and sensor-at: a released sensor near a target's edge."""
    grasping, sensor_at = f[GRASPING], f[SENSOR_AT]
    for pairs in grasp_pairs:
        for sensor, pair in zip(world.sensors, pairs, strict=False):
            held = sensor.held
            if held > 0.0:
                grasping[pair] = (held if held < 1.0 else 1.0,)
    for sensor, pairs in zip(world.sensors, sensor_pairs, strict=False):
        ds, sa, free = sensor.distance, sensor.angle, 1.0 - sensor.held
        for target, pair in zip(world.targets, pairs, strict=False):
            d = target.distance
            v = ds * ds + d * d + -2.0 * ds * d * cos(radians(sa - target.angle))
            x = sqrt(v if v > 0.0 else 0.0)
            g = x - (target.radius + 0.5)
            v = free * (1.0 if g <= 0.0 else 0.0 if g > 10.0 else (10.0 - g) / 10.0)
            if v > 0.0:
                sensor_at[pair] = (v if v < 1.0 else 1.0, x)


def beliefs(world: World, facings: bool = True, pairs: Pairs | None = None) -> Frame:
    """Every belief the rover's concepts derive in `world`.

    The id pairs are the world's, made once per run, unless `pairs` are
    given. Without `facings`, robot-facing (which no skill, motive or target
    of the rover reads) is left out, as a simulation that keeps no beliefs
    needs.
    """
    robot_pairs, grasp_pairs, sensor_pairs = world.pairs if pairs is None else pairs
    f: Frame = ({}, {}, {}, {}, {}, {})
    objects = world.objects
    for robot, row in zip(world.robots, robot_pairs, strict=False):
        _object_tables(robot, objects, row, f, facings)
    if world.sensors:
        _sensor_tables(world, grasp_pairs, sensor_pairs, f)
    return f


def closure(world: World) -> Frame:
    """A one-off belief closure (inference): one id pair per pair of entities."""
    return beliefs(world, pairs=_pairs(world))


def _pairs(world: World) -> Pairs:
    robots, sensors = world.robots, world.sensors
    return (
        [[(r.ident, b.ident) for b in world.objects] for r in robots],
        [[(r.ident, s.ident) for s in sensors] for r in robots],
        [[(s.ident, t.ident) for t in world.targets] for s in sensors],
    )


def as_beliefs(
    f: Frame,
) -> dict[tuple[str, tuple[str, ...]], tuple[float, dict[str, float]]]:
    """A frame in `benchmarks.by_hand`'s form, for the equality checks."""
    found: dict[tuple[str, tuple[str, ...]], tuple[float, dict[str, float]]] = {}
    for predicate, position in PREDICATES.items():
        name = ATTRIBUTES[position]
        for ids, belief in f[position].items():
            attrs = {} if name is None else {name: belief[1]}
            found[(predicate, ids)] = (belief[0], attrs)
    return found
