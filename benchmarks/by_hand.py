"""The rover domain written by hand in plain Python: the baseline pugu is timed against.

These functions compute what ``pugu/domains/rover/rover.pug`` says, with the
same floating-point operations in the same order, for any number of objects
and sensors, with no knowledge base, matcher or generated code:

* `beliefs`: the six concepts (robot-at, robot-oblique, robot-facing,
  robot-grasping, sensor-at, approaching) as ``{key: (veracity, attrs)}``,
  keeping veracities above 0 (the default inference threshold);
* `simulate`: one trajectory of a set of intentions, as one `Record` per
  step (beliefs, active intentions with mismatches, controls written,
  utilities), what `pugu.simulation.trajectory` produces.

A `World` is mutable: the simulation updates it in place, as a hand-written
simulation would. `World.of` reads one from a pugu percept set. The rover's
parameters are its defaults (avoid-gain 90, avoid-margin 0.1, look-ahead 3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from pugu.mind.state import Percepts

Key = tuple[str, tuple[str, ...]]
Beliefs = dict[Key, tuple[float, dict[str, Any]]]
EntityAttr = tuple[str, str, str]
Intention = tuple[str, ...]  # ("move-to", "R1", "O1")
Things = dict[str, dict[str, "Thing"]]

CAPS: dict[str, dict[str, tuple[float, float]]] = {
    "robot": {"move-rate": (-0.5, 0.5), "turn-rate": (-15.0, 15.0)},
    "sensor": {"grip-rate": (-1.0, 1.0)},
}
LOOK_AHEAD = 3.0
AVOID_MARGIN = 0.1
AVOID_GAIN = 90.0
SATISFIED = 0.99
STILL = 1e-12


@dataclass(slots=True)
class Thing:
    """One entity: its id and attribute values."""

    ident: str
    values: dict[str, Any]


@dataclass(slots=True)
class World:
    """The robots, objects and sensors, each list sorted by id."""

    robots: list[Thing]
    objects: list[Thing]
    sensors: list[Thing] = field(default_factory=list)

    @staticmethod
    def of(percepts: Percepts) -> World:
        """The world a pugu percept set describes."""

        def things(kind: str) -> list[Thing]:
            return [Thing(p.ident, dict(p.attrs)) for p in percepts.of_kind(kind)]

        return World(things("robot"), things("object"), things("sensor"))


def _clamp(value: float) -> float:
    value = value if value > 0.0 else 0.0
    return value if value < 1.0 else 1.0


def _object_beliefs(r: str, rr: float, thing: Thing, found: Beliefs) -> None:
    """robot-at, robot-oblique, robot-facing and approaching for one object."""
    o, v = thing.ident, thing.values
    d, a, radius = v["distance"], v["angle"], v["radius"]
    b = d - (rr + radius)
    at = _clamp(0.0 if b > 10.0 else 1.0 if b == 0.0 else (10.0 - b) / 10.0)
    if at > 0.0:
        found[("robot-at", (r, o))] = (at, {"distance": d})
    if a > 45.0:
        oblique = _clamp(1.0 - (a - 45.0) / 135.0)
    elif a < -45.0:
        oblique = _clamp(1.0 - (a + 45.0) / -135.0)
    else:
        oblique = 1.0
    if oblique > 0.0:
        found[("robot-oblique", (r, o))] = (oblique, {"angle": a})
    facing = _clamp(1.0 - abs(a) / 180.0)
    if facing > 0.0:
        found[("robot-facing", (r, o))] = (facing, {"angle": a})
    if v["type"] == "obstacle" and abs(a) < 90.0 and d < LOOK_AHEAD:
        c = rr + radius + AVOID_MARGIN
        half = 90.0 if d <= c else math.degrees(math.asin(c / d))
        near = _clamp(0.0 if abs(a) >= half else min(a + half, half - a) / 90.0)
        if near > 0.0:
            found[("approaching", (r, o))] = (near, {"angle": a})


def _sensor_beliefs(sensor: Thing, world: World, found: Beliefs) -> None:
    """sensor-at: a released sensor within half a unit of a target's edge."""
    ds, sa, held = (sensor.values[n] for n in ("distance", "angle", "held"))
    for thing in world.objects:
        v = thing.values
        if v["type"] != "target":
            continue
        d = v["distance"]
        cosine = math.cos(math.radians(sa - v["angle"]))
        x = math.sqrt(max(0.0, ds * ds + d * d + -2.0 * ds * d * cosine))
        g = x - (v["radius"] + 0.5)
        near = 1.0 if g <= 0.0 else 0.0 if g > 10.0 else (10.0 - g) / 10.0
        veracity = _clamp((1.0 - held) * near)
        if veracity > 0.0:
            found[("sensor-at", (sensor.ident, thing.ident))] = (
                veracity,
                {"distance": x},
            )


def beliefs(world: World) -> Beliefs:
    """Every belief the rover's concepts derive in `world`."""
    found: Beliefs = {}
    for robot in world.robots:
        r, rr = robot.ident, robot.values["radius"]
        for thing in world.objects:
            _object_beliefs(r, rr, thing, found)
        for sensor in world.sensors:
            held = _clamp(sensor.values["held"])
            if held > 0.0:
                found[("robot-grasping", (r, sensor.ident))] = (held, {})
    for sensor in world.sensors:
        _sensor_beliefs(sensor, world, found)
    return found


# ------------------------------------------------------------------ utilities


def utilities(
    world: World, found: Beliefs, goals: set[Key], achieved: set[Key]
) -> list[tuple[str, Key, float]]:
    """The rover's three motives, in file order, as ``(motive, key, value)``."""
    events: list[tuple[str, Key, float]] = []
    for robot in world.robots:
        rr = robot.values["radius"]
        for thing in world.objects:
            v = thing.values
            key: Key = ("robot-at", (robot.ident, thing.ident))
            close = v["distance"] < rr + v["radius"] + 0.25
            if v["type"] == "target" and close and key in goals and key not in achieved:
                achieved.add(key)
                events.append(("robot-at", key, 10.0))
    for robot in world.robots:
        rr = robot.values["radius"]
        for thing in world.objects:
            v = thing.values
            if v["type"] == "obstacle" and v["distance"] < rr + v["radius"]:
                events.append(
                    ("approaching", ("approaching", (robot.ident, thing.ident)), -20.0)
                )
    for key in sorted(k for k in found if k[0] == "sensor-at"):
        if found[key][0] >= SATISFIED and key in goals and key not in achieved:
            achieved.add(key)
            events.append(("sensor-at", key, 10.0))
    return events


# ------------------------------------------------------------------ skills


def _veracity(found: Beliefs, key: Key) -> float:
    belief = found.get(key)
    return 0.0 if belief is None else belief[0]


def _holds(found: Beliefs, key: Key) -> bool:
    return _veracity(found, key) >= SATISFIED


Control = tuple[float, list[tuple[EntityAttr, float]]]
"""An intention's mismatch and control values."""


def _sensor_control(
    skill: str, robot: Thing, args: list[str], things: Things, found: Beliefs
) -> Control | None:
    """The skills grasp and deposit."""
    r, sensor = robot.ident, things["sensor"].get(args[1])
    if sensor is None:
        return None
    s = sensor.ident
    if skill == "grasp":
        if not (
            sensor.values["held"] < 0.5
            and sensor.values["distance"] <= robot.values["radius"] + 0.25
        ):
            return None
        m = 1.0 - _veracity(found, ("robot-grasping", (r, s)))
        return m, [(("sensor", s, "grip-rate"), 1.0 * m)]
    thing = things["object"].get(args[2])
    if thing is None or thing.values["type"] != "target":
        return None
    o = thing.ident
    if not (
        _holds(found, ("robot-grasping", (r, s)))
        and _holds(found, ("robot-at", (r, o)))
    ):
        return None
    m = 1.0 - _veracity(found, ("sensor-at", (s, o)))
    return m, [(("sensor", s, "grip-rate"), -1.0 * m)]


def _motion_control(skill: str, r: str, thing: Thing, found: Beliefs) -> Control | None:
    """The skills move-to, turn-to-oblique, avoid-on-left and avoid-on-right."""
    o, a = thing.ident, thing.values["angle"]
    if skill == "move-to":
        if not _holds(found, ("robot-oblique", (r, o))):
            return None
        m = 1.0 - _veracity(found, ("robot-at", (r, o)))
        return m, [
            (("robot", r, "move-rate"), 0.5 * m),
            (("robot", r, "turn-rate"), a * m),
        ]
    if skill == "turn-to-oblique":
        m = 1.0 - _veracity(found, ("robot-oblique", (r, o)))
        sign = float((a > 0) - (a < 0))
        return m, [(("robot", r, "turn-rate"), 10.0 * sign * m)]
    v = thing.values
    if v["type"] != "obstacle" or not (abs(a) < 90.0 and v["distance"] < LOOK_AHEAD):
        return None
    m = 1.0 - (1.0 - _veracity(found, ("approaching", (r, o))))
    gain = AVOID_GAIN if skill == "avoid-on-left" else -1.0 * AVOID_GAIN
    return m, [(("robot", r, "turn-rate"), gain * m)]


def _control(intention: Intention, things: Things, found: Beliefs) -> Control | None:
    """The mismatch and controls of one intention, or None where it does not apply."""
    skill, *args = intention
    robot = things["robot"].get(args[0])
    if robot is None:
        return None
    if skill in ("grasp", "deposit"):
        return _sensor_control(skill, robot, args, things, found)
    thing = things["object"].get(args[1])
    return None if thing is None else _motion_control(skill, robot.ident, thing, found)


def controls(
    world: World, found: Beliefs, intentions: Sequence[Intention]
) -> tuple[dict[EntityAttr, float], list[tuple[Intention, float]]]:
    """Summed controls and the intentions that applied, with their mismatches."""
    things = {
        "robot": {t.ident: t for t in world.robots},
        "object": {t.ident: t for t in world.objects},
        "sensor": {t.ident: t for t in world.sensors},
    }
    sums: dict[EntityAttr, float] = {}
    active: list[tuple[Intention, float]] = []
    for intention in intentions:
        found_control = _control(intention, things, found)
        if found_control is None:
            continue
        m, values = found_control
        for entity_attr, value in values:
            sums[entity_attr] = sums.get(entity_attr, 0.0) + value
        active.append((intention, m))
    return sums, active


def write_controls(
    world: World, sums: dict[EntityAttr, float]
) -> dict[EntityAttr, float]:
    """Cap and write every declared control; the values written."""
    written: dict[EntityAttr, float] = {}
    for kind, group in (("robot", world.robots), ("sensor", world.sensors)):
        for thing in group:
            for attr, (low, high) in CAPS[kind].items():
                value = min(high, max(low, sums.get((kind, thing.ident, attr), 0.0)))
                thing.values[attr] = value
                written[(kind, thing.ident, attr)] = value
    return written


# ---------------------------------------------------------------- processes


def _wrap(x: float) -> float:
    return x + 360.0 * float(math.floor((180.0 - x) / 360.0))


def _dd(d: float, a: float, m: float) -> float:
    return (
        math.sqrt(max(0.0, d * d + m * m + -2.0 * d * m * math.cos(math.radians(a))))
        - d
    )


def _da(d: float, a: float, m: float) -> float:
    radians = math.radians(a)
    x = d * math.cos(radians) - m
    y = d * math.sin(radians)
    return _wrap(math.degrees(math.atan2(y, x)) - a)


def apply_processes(world: World) -> bool:
    """Add every process's changes to `world`; False when nothing changed.

    The changes of move-relative, turn-relative, their sensor versions and
    grip, summed in file order as pugu sums them (one robot).
    """
    (robot,) = world.robots
    m, t = robot.values["move-rate"], robot.values["turn-rate"]
    reach = robot.values["radius"] + 0.25
    turn = -1.0 * t
    moves: list[tuple[dict[str, Any], float, float]] = []
    for thing in world.objects:
        d, a = thing.values["distance"], thing.values["angle"]
        moves.append((thing.values, 0.0 + _dd(d, a, m), 0.0 + _da(d, a, m) + turn))
    grips: list[tuple[dict[str, Any], float]] = []
    for sensor in world.sensors:
        v = sensor.values
        if v["held"] < 0.5:
            d, a = v["distance"], v["angle"]
            moves.append((v, 0.0 + _dd(d, a, m), 0.0 + _da(d, a, m) + turn))
        g, h = v["grip-rate"], v["held"]
        if g < 0.0 or v["distance"] <= reach:
            grips.append((v, 0.0 + max(-h, min(1.0 - h, g))))
    if all(abs(dd) < STILL and abs(da) < STILL for _, dd, da in moves) and all(
        abs(dh) < STILL for _, dh in grips
    ):
        return False
    for values, dd, da in moves:
        values["distance"] = values["distance"] + dd
        values["angle"] = values["angle"] + da
    for values, dh in grips:
        values["held"] = values["held"] + dh
    return True


# --------------------------------------------------------------- trajectory


@dataclass(frozen=True, slots=True)
class Record:
    """One simulated step: what `pugu.simulation.Step` holds, as plain data."""

    beliefs: Beliefs
    active: tuple[tuple[Intention, float], ...]
    controls: dict[EntityAttr, float]
    utilities: tuple[tuple[str, Key, float], ...]


def simulate(
    world: World,
    intentions: Sequence[Intention],
    target: Key,
    goals: set[Key],
    achieved: set[Key] | None = None,
    step_limit: int = 500,
    negated: bool = False,
) -> list[Record]:
    """Every step of a trajectory from `world` (which it updates in place)."""
    done = set(achieved or ())
    records: list[Record] = []
    index = 0
    while True:
        found = beliefs(world)
        scores = tuple(utilities(world, found, goals, done))
        veracity = _veracity(found, target)
        if (1.0 - veracity if negated else veracity) >= SATISFIED or (
            index + 1 >= step_limit
        ):
            records.append(Record(found, (), {}, scores))
            return records
        sums, active = controls(world, found, intentions)
        written = write_controls(world, sums)
        records.append(Record(found, tuple(active), written, scores))
        if not apply_processes(world):
            return records
        index += 1
