"""Simulation overhead: the rover knowledge base against the same rover by hand.

Each case is a trajectory the paper's scenarios plan (basic navigation's two
motion plans, the obstacle scenario's chosen plan and its colliding first
try). pugu's `trajectory` (every step, with beliefs, active intentions,
controls and utilities) is timed against `benchmarks.by_hand.simulate`,
which produces the same records; both are first checked to give the same
trajectory, value for value.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

from benchmarks import by_hand
from benchmarks.timing import Timing, compare
from pugu.domains import resolve
from pugu.kb.load import Problem, load_problem
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.state import Percepts
from pugu.processing import initial_percepts
from pugu.simulation import Step, problem_goals, simulate, trajectory


@dataclass(frozen=True, slots=True)
class Case:
    """One trajectory: a scenario, a start and a set of intentions."""

    name: str
    problem: Problem
    start: Percepts
    intentions: tuple[Intention, ...]

    @property
    def target(self) -> Target:
        """The primary intention's target."""
        skill = self.problem.kb.skill(self.intentions[0].skill)
        assert skill is not None
        return target_of(skill, self.intentions[0].args)


def _intentions(*texts: str) -> tuple[Intention, ...]:
    return tuple(Intention(t.split()[0], tuple(t.split()[1:])) for t in texts)


def cases() -> list[Case]:
    """Basic navigation's two motion plans and two obstacle-scenario runs."""
    navigation = load_problem(resolve("rover/navigation"))
    obstacles = load_problem(resolve("rover/obstacles"))
    start = initial_percepts(navigation)
    turn = _intentions("turn-to-oblique R1 O1")
    turned = simulate(navigation, start, turn, Case("", navigation, start, turn).target)
    plan = _intentions("move-to R1 O3", "avoid-on-left R1 O1", "avoid-on-right R1 O2")
    return [
        Case("navigation: turn-to-oblique", navigation, start, turn),
        Case(
            "navigation: move-to",
            navigation,
            turned.final.percepts,
            _intentions("move-to R1 O1"),
        ),
        Case(
            "obstacles: chosen motion plan",
            obstacles,
            initial_percepts(obstacles),
            plan,
        ),
        Case(
            "obstacles: move-to alone (collides)",
            obstacles,
            initial_percepts(obstacles),
            _intentions("move-to R1 O3"),
        ),
    ]


def ours(case: Case) -> list[Step]:
    """Pugu's trajectory, every step."""
    return list(trajectory(case.problem, case.start, case.intentions, case.target))


def theirs(case: Case) -> list[by_hand.Record]:
    """The hand-written trajectory."""
    goals = {g.key for g in problem_goals(case.problem)}
    return by_hand.simulate(
        by_hand.World.of(case.start),
        [(i.skill, *i.args) for i in case.intentions],
        case.target.key,
        goals,
        step_limit=case.problem.settings.step_limit,
        negated=case.target.negated,
    )


def as_records(steps: Sequence[Step]) -> list[by_hand.Record]:
    """Pugu's steps in the hand-written records' form."""
    return [
        by_hand.Record(
            beliefs={b.key: (b.veracity, dict(b.attrs)) for b in step.state.beliefs},
            active=tuple(
                ((a.intention.skill, *a.intention.args), a.mismatch)
                for a in step.active
            ),
            controls=dict(step.controls),
            utilities=tuple((e.motive, e.key, e.value) for e in step.utilities),
        )
        for step in steps
    ]


def check(case: Case) -> int:
    """Assert that both give the same trajectory; the number of steps."""
    mine, hand = as_records(ours(case)), theirs(case)
    assert len(mine) == len(hand), (case.name, len(mine), len(hand))
    for index, (a, b) in enumerate(zip(mine, hand, strict=True)):
        assert a == b, (case.name, index, a, b)
    return len(mine)


@dataclass(frozen=True, slots=True)
class Row:
    """One case's figures."""

    name: str
    steps: int
    timing: Timing


def run(rounds: int = 7) -> list[Row]:
    """Check and time every case."""
    rows: list[Row] = []
    for case in cases():
        steps = check(case)
        timing = compare(
            [("by hand", partial(theirs, case)), ("pugu", partial(ours, case))],
            rounds=rounds,
        )
        rows.append(Row(case.name, steps, timing))
    return rows
