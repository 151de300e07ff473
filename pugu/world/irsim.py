"""The ir-sim world: a scenario executed in the ir-sim robot simulator.

``pip install 'pugu[sim]'`` installs ir-sim 2.12. The scenario's first robot
becomes an ir-sim differential-drive robot (``kinematics: diff``, a circle
of its ``^radius``) at the origin, heading 0; every other entity becomes a
static ir-sim circle at the place its ``^distance`` and ``^angle`` name. Only
``^type obstacle`` entities take part in ir-sim's collision tests: targets,
deposit sites and sensors are ``unobstructed`` objects, never obstacles.

Each cycle, `act` applies the grip process (as the built-in world does),
sends ``[^move-rate / step, radians(^turn-rate) / step]`` to ir-sim as one
step's velocity command, moves carried sensors to the robot, applies the
surprises of the new cycle, and reads ir-sim's collision status of the robot:
each new obstacle in it starts a contact episode. Percepts are computed from
ir-sim's robot and object states by the same functions the built-in world
uses (`pugu.world.percepts`), with the same seeded noise. Units, limits and
the collision mode: `pugu.world.irsim_scene`.
"""

from __future__ import annotations

import math
import random
import re
import tempfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any

from pugu.errors import PugError
from pugu.kb.load import Problem
from pugu.lang.syntax import Value
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.processing import EntityAttr, initial_percepts
from pugu.world.environment import Place, Truth
from pugu.world.irsim_scene import (
    STEP_TIME,
    Limits,
    Spec,
    entity_spec,
    load_irsim,
    obstacle_config,
    robot_limits,
    world_config,
)
from pugu.world.noise import NONE, Noise
from pugu.world.percepts import (
    REACH,
    Contacts,
    actuated,
    gripped,
    is_held,
    number,
    perceive,
    placed,
    radius_of,
)
from pugu.world.surprise import Surprise


@dataclass(slots=True)
class _Entity:
    """A non-robot entity: its percept attributes and its ir-sim object."""

    kind: str
    ident: str
    attrs: dict[str, Value]
    body: Any  # an irsim ObjectBase

    @property
    def position(self) -> tuple[float, float]:
        state = self.body.state
        return float(state[0, 0]), float(state[1, 0])


class IrsimWorld:
    """A problem's world in ir-sim, built from its initial percepts (headless)."""

    def __init__(
        self,
        problem: Problem,
        noise: Noise = NONE,
        seed: int = 0,
        surprises: Sequence[Surprise] = (),
        limits: Limits | None = None,
    ) -> None:
        """Build the scene in a new headless ir-sim environment.

        Args:
            problem: The scenario; its first robot is ir-sim's robot.
            noise: Actuation and perception noise, as in the built-in world.
            seed: The seed of the noise (and of ir-sim's own generator).
            surprises: Obstacles added or moved at a cycle.
            limits: The robot's velocity and acceleration limits; by default
                `robot_limits` (the control caps, with headroom).
        """
        irsim = load_irsim()
        self.random = random.Random(seed)
        self.noise = noise
        self.surprises = tuple(surprises)
        self.cycle = 0
        robot, others = _split(initial_percepts(problem).items)
        self.ident = robot.ident
        self.attrs = placed(robot)[2]
        specs = [entity_spec(p.ident, *placed(p)) for p in others]
        config = world_config(
            (self.ident, radius_of(self.attrs)),
            limits or robot_limits(problem),
            specs,
            ((s.x, s.y) for s in self.surprises),
        )
        self.env = _make(irsim, problem.name, config, seed)
        self.robot = self.env.robot  # ir-sim's robot object
        self.entities = [
            _Entity(p.kind, p.ident, placed(p)[2], self._body(s.name))
            for p, s in zip(others, specs, strict=True)
        ]
        self._contacts = Contacts()
        self.robot.check_collision_status()
        self._touch()

    def __enter__(self) -> IrsimWorld:
        return self

    def __exit__(
        self,
        kind: type[BaseException] | None,
        error: BaseException | None,
        trace: TracebackType | None,
    ) -> None:
        self.close()

    def close(self) -> None:
        """End the ir-sim environment (its loggers go with it)."""
        self.env.end(ending_time=0.0)

    def _body(self, name: str) -> Any:
        body = self.env.get_object_by_name(name)
        if body is None:
            raise PugError(f"ir-sim lost the object {name!r}")
        return body

    @property
    def collisions(self) -> int:
        """Contact episodes with obstacles so far, from ir-sim's collision status."""
        return self._contacts.episodes

    def pose(self) -> tuple[float, float, float]:
        """The robot's ``(x, y, heading in degrees)`` from ir-sim's state."""
        state = self.robot.state
        return float(state[0, 0]), float(state[1, 0]), math.degrees(state[2, 0])

    def percepts(self) -> Percepts:
        """Every entity, egocentric, with perception noise."""
        return self._percepts(self.noise)

    def true_percepts(self) -> Percepts:
        """The percepts without noise."""
        return self._percepts(None)

    def true_state(self) -> Percepts:
        """The general true state: every entity's attributes, without noise."""
        return self._percepts(None)

    def _percepts(self, noise: Noise | None) -> Percepts:
        x, y, heading = self.pose()
        made = [Percept.make("robot", self.ident, self.attrs)]
        for e in self.entities:
            ex, ey = e.position
            offset = (ex - x, ey - y)
            made.append(
                perceive(e.kind, e.ident, e.attrs, offset, heading, noise, self.random)
            )
        return Percepts.of(made)

    def truth(self) -> Truth:
        """The robot's true pose and every entity's place, from ir-sim."""
        places = tuple(
            Place(e.ident, *e.position, radius_of(e.attrs)) for e in self.entities
        )
        return Truth(*self.pose(), places)

    def act(self, controls: Mapping[EntityAttr, float]) -> None:
        """One cycle: grip, one ir-sim step, carry, surprises, then contacts."""
        move = self._actuated(controls, "move-rate")
        turn = self._actuated(controls, "turn-rate")
        self._grip(controls)
        self.env.step([move / STEP_TIME, math.radians(turn) / STEP_TIME])
        self._carry()
        self.cycle += 1
        due = [s for s in self.surprises if s.cycle == self.cycle]
        for surprise in due:
            self.apply(surprise)
        if due:  # the step's collision status predates the change
            self.robot.check_collision_status()
        self._touch()

    def _actuated(self, controls: Mapping[EntityAttr, float], attr: str) -> float:
        """The robot's control `attr` as executed, with actuation noise."""
        value = controls.get(("robot", self.ident, attr), 0.0)
        return actuated(value, self.noise, self.random)

    def _grip(self, controls: Mapping[EntityAttr, float]) -> None:
        x, y, _ = self.pose()
        reach = radius_of(self.attrs) + REACH
        for e in self.entities:
            rate = controls.get((e.kind, e.ident, "grip-rate"), 0.0)
            if rate == 0.0 or "held" not in e.attrs:
                continue
            ex, ey = e.position
            held = number(e.attrs.get("held", 0.0))
            new = gripped(held, rate, math.hypot(ex - x, ey - y), reach)
            if new is not None:
                e.attrs["held"] = new

    def _carry(self) -> None:
        """Move every held entity's ir-sim object to the robot."""
        carried = [e for e in self.entities if is_held(e.attrs)]
        x, y, _ = self.pose()
        for e in carried:
            e.body.set_state([x, y, 0.0])
        if carried:
            self.env.build_tree()

    def apply(self, surprise: Surprise) -> None:
        """Add or move an obstacle now (between two steps of this world)."""
        for e in self.entities:
            if e.ident == surprise.ident:
                if surprise.radius is None:
                    e.body.set_state([surprise.x, surprise.y, 0.0])
                else:
                    e.attrs["radius"] = surprise.radius
                    self.env.delete_object(e.body.id)
                    e.body = self._create(entity_spec(e.ident, *_at(surprise), e.attrs))
                self.env.build_tree()
                return
        attrs: dict[str, Value] = {"type": "obstacle", "radius": surprise.radius or 0.4}
        spec = entity_spec(surprise.ident, *_at(surprise), attrs)
        self.entities.append(
            _Entity("object", surprise.ident, attrs, self._create(spec))
        )

    def _create(self, spec: Spec) -> Any:
        body = self.env.create_obstacle(**obstacle_config(spec))
        try:
            self.env.add_object(body)
        except ValueError as error:  # a name already taken
            raise PugError(f"ir-sim rejected {spec.name!r}: {error}") from None
        return body

    def _touch(self) -> None:
        """Count each obstacle newly in ir-sim's collision status of the robot."""
        now = {body.name for body in self.robot.collision_obj}
        self._contacts.update(now)


def _split(percepts: Sequence[Percept]) -> tuple[Percept, list[Percept]]:
    """The first robot percept and the others; PugError without a robot."""
    for index, percept in enumerate(percepts):
        if percept.kind == "robot":
            return percept, [*percepts[:index], *percepts[index + 1 :]]
    raise PugError("the ir-sim world needs a robot among the scenario's percepts")


def _at(surprise: Surprise) -> tuple[float, float]:
    return surprise.x, surprise.y


def _make(irsim: Any, name: str, config: dict[str, Any], seed: int) -> Any:
    """A headless ir-sim environment from `config`, through a YAML file.

    The world takes its name from the file's, so the file is named `name`.
    """
    import yaml

    with tempfile.TemporaryDirectory(prefix="pugu-irsim-") as folder:
        path = Path(folder) / (re.sub(r"[^\w-]", "_", name) + ".yaml")
        path.write_text(yaml.safe_dump(config), encoding="utf-8")
        try:
            return irsim.make(str(path), headless=True, log_level="CRITICAL", seed=seed)
        except (KeyError, ValueError) as error:
            raise PugError(f"ir-sim rejected the scene: {error}") from None
