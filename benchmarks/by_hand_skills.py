"""The rover's skills for the tuned baseline, bound to their entities once per run.

`bind` turns an intention such as ``("move-to", "R1", "O1")`` into a closure
over its robot, object or sensor and the id pairs of the beliefs it reads.
Called with a state's `Frame`, the closure adds its controls to the
entities' sums for this step (``robot.move``, ``robot.turn``,
``sensor.grip``) and returns its mismatch, or returns None where the skill
does not apply, as `benchmarks.by_hand._control` decides.
"""

from __future__ import annotations

from collections.abc import Callable

from benchmarks.by_hand_world import (
    APPROACHING,
    AT,
    AVOID_GAIN,
    GRASPING,
    LOOK_AHEAD,
    OBLIQUE,
    SATISFIED,
    SENSOR_AT,
    Body,
    Frame,
    Robot,
    World,
)

Skill = Callable[[Frame], float | None]
Intention = tuple[str, ...]


def _never(f: Frame) -> float | None:
    """A skill whose entities do not exist (or do not fit) never applies."""
    return None


def _move_to(robot: Robot, body: Body) -> Skill:
    pair = (robot.ident, body.ident)

    def move_to(f: Frame) -> float | None:
        oblique = f[OBLIQUE].get(pair)
        if oblique is None or oblique[0] < SATISFIED:
            return None
        at = f[AT].get(pair)
        m = 1.0 - (0.0 if at is None else at[0])
        robot.move += 0.5 * m
        robot.turn += body.angle * m
        return m

    return move_to


def _turn_to_oblique(robot: Robot, body: Body) -> Skill:
    pair = (robot.ident, body.ident)

    def turn_to_oblique(f: Frame) -> float | None:
        oblique = f[OBLIQUE].get(pair)
        m = 1.0 - (0.0 if oblique is None else oblique[0])
        a = body.angle
        sign = 1.0 if a > 0 else -1.0 if a < 0 else 0.0
        robot.turn += 10.0 * sign * m
        return m

    return turn_to_oblique


def _avoid(robot: Robot, body: Body, gain: float) -> Skill:
    if body.kind != "obstacle":
        return _never
    pair = (robot.ident, body.ident)

    def avoid(f: Frame) -> float | None:
        if not (abs(body.angle) < 90.0 and body.distance < LOOK_AHEAD):
            return None
        near = f[APPROACHING].get(pair)
        m = 1.0 - (1.0 - (0.0 if near is None else near[0]))
        robot.turn += gain * m
        return m

    return avoid


def _grasp(robot: Robot, sensor: Body) -> Skill:
    pair = (robot.ident, sensor.ident)

    def grasp(f: Frame) -> float | None:
        if not (sensor.held < 0.5 and sensor.distance <= robot.reach):
            return None
        grasping = f[GRASPING].get(pair)
        m = 1.0 - (0.0 if grasping is None else grasping[0])
        sensor.grip += m  # 1.0 * m
        return m

    return grasp


def _deposit(robot: Robot, sensor: Body, body: Body) -> Skill:
    if body.kind != "target":
        return _never
    grasped, reached = (robot.ident, sensor.ident), (robot.ident, body.ident)
    placed = (sensor.ident, body.ident)

    def deposit(f: Frame) -> float | None:
        grasping, at = f[GRASPING].get(grasped), f[AT].get(reached)
        if grasping is None or grasping[0] < SATISFIED:
            return None
        if at is None or at[0] < SATISFIED:
            return None
        there = f[SENSOR_AT].get(placed)
        m = 1.0 - (0.0 if there is None else there[0])
        sensor.grip += -m  # -1.0 * m
        return m

    return deposit


def _motion(skill: str, robot: Robot, body: Body) -> Skill:
    if skill == "move-to":
        return _move_to(robot, body)
    if skill == "turn-to-oblique":
        return _turn_to_oblique(robot, body)
    if skill in ("avoid-on-left", "avoid-on-right"):
        gain = AVOID_GAIN if skill == "avoid-on-left" else -AVOID_GAIN
        return _avoid(robot, body, gain)
    raise ValueError(f"no such rover skill: {skill}")


def bind(intention: Intention, world: World) -> Skill:
    """The closure that computes `intention`'s controls and mismatch in a frame."""
    skill, *args = intention
    robots = {r.ident: r for r in world.robots}
    objects = {b.ident: b for b in world.objects}
    sensors = {s.ident: s for s in world.sensors}
    robot = robots.get(args[0])
    if skill in ("grasp", "deposit"):
        sensor = sensors.get(args[1])
        if robot is None or sensor is None:
            return _never
        if skill == "grasp":
            return _grasp(robot, sensor)
        body = objects.get(args[2])
        return _never if body is None else _deposit(robot, sensor, body)
    body = objects.get(args[1])
    return _never if robot is None or body is None else _motion(skill, robot, body)
