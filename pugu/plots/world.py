"""World-frame reconstruction of simulated runs (paper section 5, Figure 1).

Mental states are egocentric: every entity is seen at a distance and an angle
(degrees, positive to the left) from the robot. To draw a run as the paper's
Figure 1 does, pugu rebuilds the robot's pose in a fixed world frame: the
robot starts at the origin heading along +x and, at each step, the controls
recorded in the `Step` move it: first forward by ``move-rate`` along its
heading, then a turn of ``turn-rate`` degrees to the left (rover-domain.md
2.1). These are exactly the changes the rover's processes predict, so an
object placed from the pose and its egocentric coordinates stays where it is
at every step (the tests check it).

Entities of the static kind (``object``) are placed once, from the first
state. Every other entity with a distance and an angle (a ``sensor``) is
placed at each step: a carried sensor is at distance 0, so it rides with the
robot, and a released one stays where it was dropped. A step is a collision
when the robot's disc overlaps an obstacle's disc (a target site is an area
the robot may cross). Consecutive motion plans of a
task plan continue from the pose where the previous one ended.

Entry points: `motions_of` (the motion plans of a task plan, simulated
again), `world_of` (the static scene) and `place_run` (the poses of a
sequence of motion plans).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from pugu.errors import PugScenarioError
from pugu.kb.load import Problem
from pugu.mind.beliefs import BeliefKey, Percept
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import Percepts
from pugu.plans import TaskPlan
from pugu.simulation import Step, problem_goals, sampled_trajectory


@dataclass(frozen=True, slots=True)
class Motion:
    """One motion plan to draw: its label, its target and its simulated steps."""

    label: str
    target: Target
    steps: tuple[Step, ...]


def intentions_label(intentions: Sequence[Intention]) -> str:
    """``(move-to R1 O3)(avoid-on-left R1 O1)``, as Table 3 writes a motion plan."""
    return "".join(i.text() for i in intentions)


def motions_of(problem: Problem, plan: TaskPlan) -> tuple[Motion, ...]:
    """The motion plans of `plan` in execution order, with their trajectories."""
    return tuple(
        Motion(intentions_label(m.intentions), m.target, tuple(m.trajectory(problem)))
        for m in plan.motion_plans
    )


def sampled_runs(
    problem: Problem, world: World, plan: TaskPlan, count: int
) -> tuple[Run, ...]:
    """`count` sampled futures of `plan` in the world frame (a fan to draw).

    Future j runs each motion plan's sampled future j (``plan-seed``, the
    ``plan-*-noise`` settings and the knowledge's distributions), each from
    the pose where the previous one ended.
    """
    runs: list[Run] = []
    for index in range(count):
        motions = tuple(
            Motion(
                intentions_label(m.intentions),
                m.target,
                tuple(
                    sampled_trajectory(
                        problem,
                        m.start.percepts,
                        m.intentions,
                        m.target,
                        index,
                        m.achieved_before,
                    )
                ),
            )
            for m in plan.motion_plans
        )
        runs.append(place_run(world, f"sampled future {index + 1}", motions))
    return tuple(runs)


def series_beliefs(problem: Problem, motions: Sequence[Motion]) -> list[BeliefKey]:
    """The beliefs a time series shows: the goals, then each motion plan's target."""
    keys: list[BeliefKey] = []
    for key in [g.key for g in problem_goals(problem)] + [
        m.target.key for m in motions
    ]:
        if key not in keys:
            keys.append(key)
    return keys


@dataclass(frozen=True, slots=True, kw_only=True)
class Kinematics:
    """The percept types and attribute names the reconstruction reads."""

    robot: str = "robot"
    static: str = "object"
    move: str = "move-rate"
    turn: str = "turn-rate"
    distance: str = "distance"
    angle: str = "angle"
    radius: str = "radius"
    role: str = "type"
    obstacle: str = "obstacle"  # the role of solid entities: overlaps collide


ROVER = Kinematics()
"""The names of the shipped rover domain."""


@dataclass(frozen=True, slots=True)
class Pose:
    """A position in the world frame and a heading (degrees, anticlockwise)."""

    x: float
    y: float
    heading: float

    def place(self, distance: float, angle: float) -> tuple[float, float]:
        """The world position of what is seen at `distance` and `angle` from here."""
        direction = math.radians(self.heading + angle)
        return (
            self.x + distance * math.cos(direction),
            self.y + distance * math.sin(direction),
        )


ORIGIN = Pose(0.0, 0.0, 0.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class Disc:
    """An entity drawn as a circle to scale: ``role`` is its ``^type`` or kind."""

    kind: str
    ident: str
    role: str
    x: float
    y: float
    radius: float


@dataclass(frozen=True, slots=True, kw_only=True)
class Frame:
    """One simulated state in the world frame."""

    index: int  # the step within its motion plan
    pose: Pose
    movers: tuple[Disc, ...]  # entities placed at this step (sensors)
    collisions: tuple[str, ...]  # ids of obstacles the robot overlaps


@dataclass(frozen=True, slots=True, kw_only=True)
class Segment:
    """One motion plan of a run: its intentions, steps and world frames."""

    label: str
    steps: tuple[Step, ...]
    frames: tuple[Frame, ...]

    @property
    def start(self) -> Pose:
        """The pose where this motion plan begins."""
        return self.frames[0].pose


@dataclass(frozen=True, slots=True, kw_only=True)
class Run:
    """Motion plans executed one after another, as one path in the world."""

    label: str
    segments: tuple[Segment, ...]

    @property
    def frames(self) -> tuple[Frame, ...]:
        """Every frame, motion plan after motion plan."""
        return tuple(f for s in self.segments for f in s.frames)

    @property
    def states(self) -> int:
        """Simulated states, the state shared by consecutive plans counted twice."""
        return sum(len(s.steps) for s in self.segments)

    @property
    def utility(self) -> float:
        """The sum of every utility the motives gave along the run."""
        return sum(
            e.value for s in self.segments for st in s.steps for e in st.utilities
        )

    @property
    def collisions(self) -> tuple[str, ...]:
        """The obstacles the robot overlaps at some step, sorted."""
        return tuple(sorted({c for f in self.frames for c in f.collisions}))


@dataclass(frozen=True, slots=True, kw_only=True)
class World:
    """The static scene: the robot's id and size, and the static entities."""

    robot: str
    robot_radius: float
    statics: tuple[Disc, ...]
    kinematics: Kinematics = ROVER


def world_of(
    percepts: Percepts, kinematics: Kinematics = ROVER, scene: bool = True
) -> World:
    """The scene of a first state, with the robot at the origin heading +x.

    With `scene`, a state with no robot or nothing egocentric to place (no
    entity with a distance and an angle) is an error rather than an empty
    picture; without it (a time series), a state with no robot gives a world
    with no robot and no scene, whose runs stay at the origin.
    """
    kin = kinematics
    robots = percepts.of_kind(kin.robot)
    if not robots and not scene:  # a time series needs no robot (any domain)
        return World(robot="", robot_radius=0.0, statics=(), kinematics=kinematics)
    if not robots:
        raise PugScenarioError(
            f"nothing to draw in a world frame: the scenario has no {kin.robot!r} "
            "with egocentric coordinates (as in the rover domain), and its knowledge "
            "declares no (positions (TYPE ^X ^Y) ...); --series still draws the run "
            "over time"
        )
    statics = tuple(
        disc
        for p in percepts.of_kind(kin.static)
        if (disc := _disc(p, ORIGIN, kin)) is not None
    )
    placed = [p for p in percepts.items if _disc(p, ORIGIN, kin) is not None]
    if scene and not placed:
        raise PugScenarioError(
            "nothing to draw in a world frame: no percept has ^"
            f"{kin.distance} and ^{kin.angle} (egocentric coordinates, as in the "
            "rover domain), and the knowledge declares no (positions (TYPE ^X ^Y) "
            "...); --series still draws the run over time"
        )
    robot = robots[0]
    return World(
        robot=robot.ident,
        robot_radius=_number(robot, kinematics.radius) or 0.0,
        statics=statics,
        kinematics=kinematics,
    )


def place_run(
    world: World, label: str, motions: Sequence[Motion], start: Pose = ORIGIN
) -> Run:
    """The run of `motions` in the world frame, in execution order."""
    segments: list[Segment] = []
    pose = start
    for motion in motions:
        frames: list[Frame] = []
        for step in motion.steps:
            frames.append(_frame(world, step, pose))
            pose = advance(world, pose, step)
        segments.append(
            Segment(label=motion.label, steps=motion.steps, frames=tuple(frames))
        )
        if frames:
            pose = frames[-1].pose  # the next plan starts from this state
    return Run(label=label, segments=tuple(segments))


def advance(world: World, pose: Pose, step: Step) -> Pose:
    """The pose after `step`'s controls: translate forward, then rotate left."""
    kin = world.kinematics
    controls = dict(step.controls)
    move = controls.get((kin.robot, world.robot, kin.move), 0.0)
    turn = controls.get((kin.robot, world.robot, kin.turn), 0.0)
    x, y = pose.place(move, 0.0)
    return Pose(x, y, pose.heading + turn)


def _frame(world: World, step: Step, pose: Pose) -> Frame:
    kin = world.kinematics
    percepts = step.state.percepts
    movers = tuple(
        disc
        for p in percepts.items
        if p.kind not in (kin.robot, kin.static)
        and (disc := _disc(p, pose, kin)) is not None
    )
    collisions = tuple(
        p.ident
        for p in percepts.of_kind(kin.static)
        if p.attr(kin.role) == kin.obstacle and _overlaps(p, world.robot_radius, kin)
    )
    return Frame(index=step.index, pose=pose, movers=movers, collisions=collisions)


def _overlaps(percept: Percept, robot_radius: float, kin: Kinematics) -> bool:
    distance = _number(percept, kin.distance)
    radius = _number(percept, kin.radius) or 0.0
    return distance is not None and distance < robot_radius + radius


def _disc(percept: Percept, pose: Pose, kin: Kinematics) -> Disc | None:
    """`percept` placed from `pose`, or None if it has no distance and angle."""
    distance = _number(percept, kin.distance)
    angle = _number(percept, kin.angle)
    if distance is None or angle is None:
        return None
    x, y = pose.place(distance, angle)
    role = percept.attr(kin.role)
    return Disc(
        kind=percept.kind,
        ident=percept.ident,
        role=role if isinstance(role, str) else percept.kind,
        x=x,
        y=y,
        radius=max(0.0, _number(percept, kin.radius) or 0.0),
    )


def _number(percept: Percept, name: str) -> float | None:
    value = percept.attr(name)
    return float(value) if isinstance(value, int | float) else None
