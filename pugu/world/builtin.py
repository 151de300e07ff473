"""The built-in world: a differential-drive robot among circular objects.

The world frame has the robot's start at the origin, heading 0 along x, and
y to the left. Each cycle the robot translates forward by its ``^move-rate``
and then rotates by its ``^turn-rate`` in degrees (rover domain, section
2.1), each scaled by actuation noise. Sensors can be carried: a sensor whose
``^held`` is at least 0.5 moves with the robot, and ``^grip-rate`` grasps
(+, only within the robot's radius plus 0.25 of the sensor) or releases (-)
as the domain's grip process says. Perception reports every entity in
egocentric polar coordinates with Gaussian noise on distance and angle. A
collision is a contact episode with an obstacle (centre distance below the
sum of the radii), counted once per episode.
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from pugu.kb.load import Problem
from pugu.lang.syntax import Value
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.processing import EntityAttr, initial_percepts
from pugu.world.environment import Place, Truth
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
    wrap,
)
from pugu.world.surprise import Surprise


@dataclass(slots=True)
class _Body:
    """An entity in the world frame with the attributes it is perceived with."""

    kind: str
    ident: str
    x: float
    y: float
    attrs: dict[str, Value]

    @property
    def radius(self) -> float:
        return radius_of(self.attrs)

    @property
    def held(self) -> bool:
        return is_held(self.attrs)


class BuiltinWorld:
    """The embedded world, built from a problem's initial percepts."""

    def __init__(
        self,
        problem: Problem,
        noise: Noise = NONE,
        seed: int = 0,
        surprises: Sequence[Surprise] = (),
    ) -> None:
        self.random = random.Random(seed)
        self.noise = noise
        self.surprises = tuple(surprises)
        self.cycle = 0
        self.x = self.y = self.heading = 0.0
        self.bodies: list[_Body] = []
        self.robot: _Body | None = None
        self._contacts = Contacts()
        for percept in initial_percepts(problem).items:
            self._add(percept)
        self._touch()

    def _add(self, percept: Percept) -> None:
        x, y, attrs = placed(percept)
        body = _Body(percept.kind, percept.ident, x, y, attrs)
        if percept.kind == "robot" and self.robot is None:
            self.robot = body
        else:
            self.bodies.append(body)

    @property
    def collisions(self) -> int:
        """Contact episodes with obstacles so far."""
        return self._contacts.episodes

    def percepts(self) -> Percepts:
        """Every entity, egocentric, with perception noise."""
        return self._percepts(noisy=True)

    def truth(self) -> Truth:
        """The robot's true pose and every entity's place."""
        places = tuple(Place(b.ident, b.x, b.y, b.radius) for b in self.bodies)
        return Truth(self.x, self.y, self.heading, places)

    def true_percepts(self) -> Percepts:
        """The percepts without noise."""
        return self._percepts(noisy=False)

    def true_state(self) -> Percepts:
        """The general true state: every entity's attributes, without noise."""
        return self.true_percepts()

    def _percepts(self, noisy: bool) -> Percepts:
        made = []
        if self.robot is not None:
            made.append(Percept.make("robot", self.robot.ident, self.robot.attrs))
        for body in self.bodies:
            made.append(self._perceive(body, noisy))
        return Percepts.of(made)

    def _perceive(self, body: _Body, noisy: bool) -> Percept:
        offset = (body.x - self.x, body.y - self.y)
        noise = self.noise if noisy else None
        return perceive(
            body.kind, body.ident, body.attrs, offset, self.heading, noise, self.random
        )

    def act(self, controls: Mapping[EntityAttr, float]) -> None:
        """One cycle: grip, translate, rotate, carry, then note contacts."""
        robot = self.robot
        if robot is not None:
            move = self._actuated(
                controls.get(("robot", robot.ident, "move-rate"), 0.0)
            )
            turn = self._actuated(
                controls.get(("robot", robot.ident, "turn-rate"), 0.0)
            )
            self._grip(controls)
            rad = math.radians(self.heading)
            self.x += move * math.cos(rad)
            self.y += move * math.sin(rad)
            self.heading = wrap(self.heading + turn)
            for body in self.bodies:
                if body.held:
                    body.x, body.y = self.x, self.y
        self.cycle += 1
        for surprise in self.surprises:
            if surprise.cycle == self.cycle:
                self.apply(surprise)
        self._touch()

    def _actuated(self, value: float) -> float:
        return actuated(value, self.noise, self.random)

    def _grip(self, controls: Mapping[EntityAttr, float]) -> None:
        assert self.robot is not None
        for body in self.bodies:
            rate = controls.get((body.kind, body.ident, "grip-rate"), 0.0)
            held = number(body.attrs.get("held", 0.0))
            if rate == 0.0 or "held" not in body.attrs:
                continue
            distance = math.hypot(body.x - self.x, body.y - self.y)
            new = gripped(held, rate, distance, self.robot.radius + REACH)
            if new is not None:
                body.attrs["held"] = new

    def apply(self, surprise: Surprise) -> None:
        """Add, move, change or remove an entity now."""
        if surprise.action == "remove":
            self.bodies = [b for b in self.bodies if b.ident != surprise.ident]
            return
        if surprise.action == "set":
            for body in (*self.bodies, *((self.robot,) if self.robot else ())):
                if body.ident == surprise.ident and surprise.value is not None:
                    assert surprise.attr is not None
                    body.attrs[surprise.attr] = surprise.value
            return
        for body in self.bodies:
            if body.ident == surprise.ident:
                body.x, body.y = surprise.x, surprise.y
                if surprise.radius is not None:
                    body.attrs["radius"] = surprise.radius
                return
        attrs: dict[str, Value] = {"type": "obstacle", "radius": surprise.radius or 0.4}
        self.bodies.append(
            _Body("object", surprise.ident, surprise.x, surprise.y, attrs)
        )

    def _touch(self) -> None:
        """Count each new contact episode with an obstacle."""
        if self.robot is None:
            return
        now = {
            b.ident
            for b in self.bodies
            if b.attrs.get("type") == "obstacle"
            and math.hypot(b.x - self.x, b.y - self.y) < b.radius + self.robot.radius
        }
        self._contacts.update(now)
