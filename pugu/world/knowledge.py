"""The knowledge world: a world whose true dynamics are a knowledge base's.

Its true state is the scenario's entities with their attributes (the
declared controls at 0 to begin with). Each cycle (`act`) it writes the
controls the agent sent (capped by the agent) into the state, each scaled by
its actuation noise (``1 + N(0, deviation)``), then runs the processes of
its knowledge -- the agent's own, or a world file's that differs from them
-- once, by `pugu.prediction.predict`,
the same one cycle of state processing mental simulation runs; then it
makes the surprises of the new cycle happen. Percepts are the true state
with seeded Gaussian noise on the attributes the profile names (numbers
only; the controls are perceived as sent). Contacts with ``^type
obstacle`` entities are not modelled: `collisions` stays 0, and a domain
says what must not happen with a maintenance motive (a violation).
"""

from __future__ import annotations

import math
import random
from collections.abc import Mapping, Sequence

from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.lang.syntax import Value
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.perturb import actuated
from pugu.prediction import predict
from pugu.processing import EntityAttr, Processing, initial_percepts
from pugu.world.environment import Place, Truth
from pugu.world.profile import Profile
from pugu.world.surprise import Surprise


class KnowledgeWorld:
    """A scenario's world run by the processes of a knowledge base.

    Args:
        problem: The scenario (its entities are the world's).
        dynamics: The problem whose processes are the true dynamics (a world
            file's); by default `problem` itself.
        profile: Perception and actuation deviations by type and attribute.
        seed: The seed of the noise.
        surprises: Changes to the true state at a cycle (checked beforehand
            by `pugu.world.surprise_check`).
    """

    def __init__(
        self,
        problem: Problem,
        dynamics: Problem | None = None,
        profile: Profile | None = None,
        seed: int = 0,
        surprises: Sequence[Surprise] = (),
    ) -> None:
        self.dynamics = dynamics or problem
        # No caps: the agent capped what it sends, and the world executes it
        # with its noise (a saturated command too, as ir-sim's headroom does).
        self.processing = Processing(self.dynamics, (), ())
        self.declared = sorted({(c.kind, c.attr) for c in problem.controls})
        self.profile = profile or Profile()
        self.random = random.Random(seed)
        self.surprises = tuple(surprises)
        self.cycle = 0
        self.state = initial_percepts(problem)

    @property
    def collisions(self) -> int:
        """Contact episodes: the knowledge world does not model contact."""
        return 0

    def true_state(self) -> Percepts:
        """Every entity with its true attributes."""
        return self.state

    def percepts(self) -> Percepts:
        """The true state with perception noise, drawn entity by entity."""
        if not self.profile.perceive:
            return self.state
        return Percepts.of(self._perceived(p) for p in self.state.items)

    def _perceived(self, percept: Percept) -> Percept:
        noisy: dict[str, Value] = {}
        for attr, value in percept.attrs:
            deviation = self.profile.perceive.get((percept.kind, attr), 0.0)
            if deviation > 0.0 and isinstance(value, int | float):
                noisy[attr] = value + self.random.gauss(0.0, deviation)
        return percept.replaced(noisy) if noisy else percept

    def truth(self) -> Truth:
        """The first robot's pose and every other entity's place.

        The pose is the robot's ``^x``, ``^y`` and ``^heading`` (0 when it has
        none); a place is an entity with an ``^x``.
        """
        robot = next(iter(self.state.of_kind("robot")), None)
        pose = [_number(robot, a) for a in ("x", "y", "heading")]
        places = tuple(
            Place(p.ident, _number(p, "x"), _number(p, "y"), _number(p, "radius"))
            for p in self.state.items
            if p is not robot and isinstance(p.attr("x"), int | float)
        )
        return Truth(pose[0], pose[1], pose[2], places)

    def act(self, controls: Mapping[EntityAttr, float]) -> None:
        """One cycle: the actuated controls, the processes, then the surprises."""
        sent = {
            (kind, ident, attr): 0.0
            for kind, attr in self.declared
            for ident, _ in self.state.rows.get(kind, ())
        }  # a declared control not sent is 0, as in mental simulation
        sent.update(controls)
        sent = {
            key: self._actuated(key, value)
            for key, value in sorted(sent.items())
            if self.state.get(key[0], key[1]) is not None
        }
        dynamics = self.dynamics
        state = infer(dynamics.kb, self.state, dynamics.settings)
        prediction = predict(self.processing, state, sent)
        if prediction.percepts is not None:
            self.state = prediction.percepts
        else:
            self.state = self.processing.write(self.state, sent)[0]
        self.cycle += 1
        for surprise in self.surprises:
            if surprise.cycle == self.cycle:
                self.apply(surprise)

    def _actuated(self, key: EntityAttr, value: float) -> float:
        deviation = self.profile.act.get((key[0], key[2]), 0.0)
        return actuated(value, deviation, self.random)

    def apply(self, surprise: Surprise) -> None:
        """Move, change or remove an entity of the true state now."""
        made: list[Percept] = []
        for percept in self.state.items:
            if percept.ident != surprise.ident:
                made.append(percept)
            elif surprise.action == "set" and surprise.attr is not None:
                assert surprise.value is not None
                made.append(percept.replaced({surprise.attr: surprise.value}))
            elif surprise.action == "move":
                where: dict[str, Value] = {"x": surprise.x}
                if percept.attr("y") is not None:
                    where["y"] = surprise.y
                made.append(percept.replaced(where))
        self.state = Percepts.of(made)


def _number(percept: Percept | None, attr: str) -> float:
    value = None if percept is None else percept.attr(attr)
    return (
        float(value) if isinstance(value, int | float) and math.isfinite(value) else 0.0
    )
