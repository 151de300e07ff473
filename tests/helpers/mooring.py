"""The shipped mooring domain (PID control): its scenario and its runs."""

from __future__ import annotations

from collections.abc import Mapping

from pugu.domains import resolve
from pugu.inference import infer
from pugu.kb.load import Problem, load_problem
from pugu.lang.syntax import Value
from pugu.mind.intentions import Intention, target_of
from pugu.mind.state import Percepts
from pugu.processing import EntityAttr, Processing, apply_changes, initial_percepts
from pugu.simulation import Step, trajectory
from pugu.world.environment import Truth

THRUST = ("robot", "B1", "thrust")
"""The boat's one control attribute."""


def mooring(**overrides: Value) -> Problem:
    """The shipped ``mooring/hold-pid`` scenario, settings overridden by keyword."""
    pairs = [(k.replace("_", "-"), v) for k, v in overrides.items()]
    return load_problem(resolve("mooring/hold-pid"), pairs)


def holding(problem: Problem, skill: str = "hold-pid") -> list[Step]:
    """Every step of `skill` applied to the boat B1 and the buoy M1."""
    rule = problem.kb.skill(skill)
    assert rule is not None
    intention = Intention(skill, ("B1", "M1"))
    start = initial_percepts(problem)
    target = target_of(rule, intention.args)
    return list(trajectory(problem, start, [intention], target))


class ProcessWorld:
    """A world that runs the knowledge's own processes (an `Environment`).

    The built-in world is the rover's; this one moves the boat as the
    mooring knowledge says, with the current's speed optionally changed
    (`current`), so execution can be tested against the mental simulation.
    """

    def __init__(self, problem: Problem, current: float | None = None) -> None:
        self.problem = problem
        self.processing = Processing.of(problem)
        percepts = initial_percepts(problem)
        if current is not None:
            percepts = apply_changes(
                percepts, {("current", "W1", "speed"): current + 0.05}
            )
        self.now = percepts
        self.history: list[Percepts] = [percepts]

    def percepts(self) -> Percepts:
        return self.now

    def act(self, controls: Mapping[EntityAttr, float]) -> None:
        written, _ = self.processing.write(self.now, controls)
        state = infer(self.problem.kb, written, self.problem.settings)
        self.now = apply_changes(written, self.processing.changes(written, state))
        self.history.append(self.now)

    @property
    def collisions(self) -> int:
        return 0

    def truth(self) -> Truth:
        return Truth(0.0, 0.0, 0.0, ())


def boat_x(percepts: Percepts) -> float:
    """The boat's position in a percept set."""
    value = percepts.by_ident[("robot", "B1")].attr("x")
    assert isinstance(value, float)
    return value
