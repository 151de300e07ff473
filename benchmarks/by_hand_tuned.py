"""The rover's trajectory by hand, tuned: the same records as `benchmarks.by_hand`.

`benchmarks.by_hand` stays as it is, the reference of the tuning. This is the
same simulation as a good Python programmer would write it (what changed is
listed in `benchmarks.by_hand_world` and `benchmarks.by_hand_skills`): the
same per-step records (beliefs with veracities and values, the active
intentions with their mismatches, the controls written, the utilities) from
the same floating-point operations in the same order, so that they equal
pugu's value for value. A record is stored without repeating what does not
change within a run: the controls as values in the order of the run's
`Trajectory.control_keys`, the mismatches in the order of its intentions
(None where an intention does not apply).

`Motives`, `write_controls` and `predict` are shared with the summary-only
variant, `benchmarks.by_hand_summary`.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass
from math import atan2, cos, degrees, floor, radians, sin, sqrt

from benchmarks.by_hand_skills import Intention, bind
from benchmarks.by_hand_world import (
    PREDICATES,
    SATISFIED,
    SENSOR_AT,
    STILL,
    Body,
    Frame,
    World,
    beliefs,
)

Key = tuple[str, tuple[str, ...]]
Event = tuple[str, Key, float]
"""A utility event as `benchmarks.by_hand` records it: ``(motive, key, value)``."""
EntityAttr = tuple[str, str, str]


class Motives:
    """The rover's three motives, bound to a world and its goals once per run."""

    def __init__(self, world: World, goals: Collection[Key], achieved: set[Key]):
        self.achieved = achieved
        self.targets: list[tuple[Body, float, Event]] = []
        self.obstacles: list[tuple[Body, float, Event]] = []
        for robot in world.robots:
            rr = robot.radius
            for body in world.targets:
                key: Key = ("robot-at", (robot.ident, body.ident))
                if key in goals and key not in achieved:
                    limit = rr + body.radius + 0.25
                    self.targets.append((body, limit, ("robot-at", key, 10.0)))
            for body in world.obstacles:
                key = ("approaching", (robot.ident, body.ident))
                event = ("approaching", key, -20.0)
                self.obstacles.append((body, rr + body.radius, event))
        self.sensors = [
            (key[1], ("sensor-at", key, 10.0))
            for key in sorted(goals)
            if key[0] == "sensor-at" and key not in achieved
        ]

    def score(self, f: Frame) -> tuple[Event, ...]:
        """This state's events, in the motives' order (file order)."""
        events: list[Event] = []
        for body, limit, event in self.targets:
            if body.distance < limit:
                events.append(event)
        for body, limit, event in self.obstacles:
            if body.distance < limit:
                events.append(event)
        if self.sensors:
            table = f[SENSOR_AT]
            for pair, event in self.sensors:
                belief = table.get(pair)
                if belief is not None and belief[0] >= SATISFIED:
                    events.append(event)
        if not events:
            return ()
        self._achieve(events)
        return tuple(events)

    def _achieve(self, events: list[Event]) -> None:
        done = {e[1] for e in events if e[2] > 0.0}
        if done:
            self.achieved |= done
            self.targets = [t for t in self.targets if t[2][1] not in done]
            self.sensors = [s for s in self.sensors if s[1][1] not in done]


def write_controls(world: World) -> tuple[float, ...]:
    """Cap the sums (``min(high, max(low, sum))``, as comparisons); the values.

    The capped values replace the sums, for `predict`, which commits them to
    the entities' controls and zeroes the sums for the next step.
    """
    written: list[float] = []
    for robot in world.robots:
        v = robot.move
        v = v if v > -0.5 else -0.5
        robot.move = v = v if v < 0.5 else 0.5
        written.append(v)
        v = robot.turn
        v = v if v > -15.0 else -15.0
        robot.turn = v = v if v < 15.0 else 15.0
        written.append(v)
    for sensor in world.sensors:
        v = sensor.grip
        v = v if v > -1.0 else -1.0
        sensor.grip = v = v if v < 1.0 else 1.0
        written.append(v)
    return tuple(written)


def control_keys(world: World) -> tuple[EntityAttr, ...]:
    """The keys of `write_controls`'s values, in its order."""
    keys: list[EntityAttr] = []
    for robot in world.robots:
        keys += [
            ("robot", robot.ident, "move-rate"),
            ("robot", robot.ident, "turn-rate"),
        ]
    keys += [("sensor", s.ident, "grip-rate") for s in world.sensors]
    return tuple(keys)


def predict(world: World) -> bool:
    """Apply the processes to `world` and commit the written controls.

    False, with `world` unchanged, when every change is below 1e-12 (the run
    ends: a `World` serves one run). One robot, as in
    `benchmarks.by_hand.apply_processes`: move- and turn-relative change
    each object's (and free sensor's) distance and angle, grip the held.
    """
    (robot,) = world.robots
    sensors = world.sensors
    free = [s for s in sensors if s.held < 0.5] if sensors else sensors
    bodies = world.objects + free if free else world.objects
    m, t = robot.move, robot.turn
    turn, moved = -t, False
    for body in bodies:
        d, a = body.distance, body.angle
        r = radians(a)
        c = cos(r)
        v = d * d + m * m + -2.0 * d * m * c
        body.dd = dd = 0.0 + (sqrt(v if v > 0.0 else 0.0) - d)
        w = degrees(atan2(d * sin(r), d * c - m)) - a
        body.da = da = 0.0 + (w + 360.0 * floor((180.0 - w) / 360.0)) + turn
        if not moved and not (abs(dd) < STILL and abs(da) < STILL):
            moved = True
    gripped = _grips(sensors, robot.reach) if sensors else sensors
    if not (moved or any(not abs(s.dh) < STILL for s in gripped)):
        return False
    for body in bodies:
        body.distance = body.distance + body.dd
        body.angle = body.angle + body.da
    for s in gripped:
        s.held = s.held + s.dh
    robot.move_rate, robot.turn_rate, robot.move, robot.turn = m, t, 0.0, 0.0
    for s in sensors:
        s.grip_rate, s.grip = s.grip, 0.0
    return True


def _grips(sensors: list[Body], reach: float) -> list[Body]:
    """The sensors that grip changes (their change in ``dh``)."""
    gripped: list[Body] = []
    for s in sensors:
        g, h = s.grip, s.held
        if g < 0.0 or s.distance <= reach:
            low, high = -h, 1.0 - h
            v = g if g < high else high
            s.dh = 0.0 + (v if v > low else low)
            gripped.append(s)
    return gripped


Step = tuple[Frame, tuple[float | None, ...], tuple[float, ...], tuple[Event, ...]]
"""One simulated step's record: its beliefs, the mismatches by intention (None
where one does not apply), the controls written by `Trajectory.control_keys`,
and the utilities; mismatches and controls are empty at the last step. A
plain tuple: a named tuple costs a Python call per step."""


@dataclass(frozen=True, slots=True)
class Trajectory:
    """Every step of a run, and what its records are ordered by."""

    intentions: tuple[Intention, ...]
    control_keys: tuple[EntityAttr, ...]
    steps: list[Step]


def simulate(
    world: World,
    intentions: Sequence[Intention],
    target: Key,
    goals: Collection[Key],
    achieved: Collection[Key] = (),
    step_limit: int = 500,
    negated: bool = False,
) -> Trajectory:
    """Every step of a trajectory from `world` (which it updates in place)."""
    skills = [bind(i, world) for i in intentions]
    motives = Motives(world, goals, set(achieved))
    position, pair = PREDICATES[target[0]], target[1]
    steps: list[Step] = []
    run = Trajectory(tuple(intentions), control_keys(world), steps)
    index = 0
    while True:
        f = beliefs(world)
        scores = motives.score(f)
        belief = f[position].get(pair)
        v = 0.0 if belief is None else belief[0]
        if (1.0 - v if negated else v) >= SATISFIED or index + 1 >= step_limit:
            steps.append((f, (), (), scores))
            return run
        mismatches = tuple([skill(f) for skill in skills])
        steps.append((f, mismatches, write_controls(world), scores))
        if not predict(world):
            return run
        index += 1
