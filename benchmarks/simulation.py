"""Simulation overhead: the rover knowledge base against the same rover by hand.

Each case is a trajectory the paper's scenarios plan (basic navigation's two
motion plans, the obstacle scenario's chosen plan and its colliding first
try). Five contenders are timed alternately, round by round:

* `benchmarks.by_hand.simulate`, the reference of the tuning (unchanged);
* `benchmarks.by_hand_tuned.simulate`, the same records written as a good
  Python programmer would;
* `benchmarks.by_hand_summary.simulate`, keeping only what a planner keeps;
* pugu's `trajectory` (every step, with beliefs, active intentions, controls
  and utilities), which the first two produce too;
* pugu's `simulate` (the summary a planner keeps), which the third produces.

Each is first checked to give the same results as pugu, value for value
(`check`, `check_tuned`, `check_summary`). `plan_cases` gives every motion
plan of the shipped rover scenarios' plans, for the tests.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial

from benchmarks import by_hand, by_hand_summary, by_hand_tuned
from benchmarks.by_hand_world import World, as_beliefs
from benchmarks.timing import Timing, compare
from pugu.domains import resolve
from pugu.kb.load import Problem, load_problem
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.state import Percepts
from pugu.processing import initial_percepts
from pugu.simulation import Simulation, Step, problem_goals, simulate, trajectory
from pugu.task import plan_task


@dataclass(frozen=True, slots=True)
class Case:
    """One trajectory: a scenario, a start and a set of intentions."""

    name: str
    problem: Problem
    start: Percepts
    intentions: tuple[Intention, ...]
    achieved: frozenset[tuple[str, tuple[str, ...]]] = frozenset()

    @property
    def target(self) -> Target:
        """The primary intention's target."""
        skill = self.problem.kb.skill(self.intentions[0].skill)
        assert skill is not None
        return target_of(skill, self.intentions[0].args)


SHIPPED = ("navigation", "obstacles", "delivery", "selection")
"""The shipped rover scenarios."""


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


def plan_cases(names: Sequence[str] = SHIPPED) -> list[Case]:
    """Every motion plan of the plans pugu finds for these rover scenarios."""
    found: list[Case] = []
    for name in names:
        problem = load_problem(resolve(f"rover/{name}"))
        for number, plan in enumerate(plan_task(problem).plans):
            for motion in plan.motion_plans:
                found.append(
                    Case(
                        f"{name}: plan {number}, {motion.primary.text()}",
                        problem,
                        motion.start.percepts,
                        motion.intentions,
                        motion.achieved_before,
                    )
                )
    return found


def ours(case: Case) -> list[Step]:
    """Pugu's trajectory, every step.

    `achieved` is passed only when there is some, so that
    `benchmarks.snapshot` can time older trees with this function.
    """
    given = (case.achieved,) if case.achieved else ()
    return list(
        trajectory(case.problem, case.start, case.intentions, case.target, *given)
    )


def ours_summary(case: Case) -> Simulation:
    """Pugu's simulation summary, what its planners keep."""
    return simulate(
        case.problem, case.start, case.intentions, case.target, case.achieved
    )


Arguments = dict[str, object]


def arguments(case: Case) -> Arguments:
    """The hand-written simulations' arguments besides the world (made untimed)."""
    return {
        "intentions": [(i.skill, *i.args) for i in case.intentions],
        "target": case.target.key,
        "goals": {g.key for g in problem_goals(case.problem)},
        "achieved": set(case.achieved),
        "step_limit": case.problem.settings.step_limit,
        "negated": case.target.negated,
    }


def theirs(case: Case, given: Arguments | None = None) -> list[by_hand.Record]:
    """The hand-written trajectory."""
    kwargs = arguments(case) if given is None else given
    return by_hand.simulate(by_hand.World.of(case.start), **kwargs)  # type: ignore[arg-type]


def tuned(case: Case, given: Arguments | None = None) -> by_hand_tuned.Trajectory:
    """The tuned hand-written trajectory."""
    kwargs = arguments(case) if given is None else given
    return by_hand_tuned.simulate(World.of(case.start), **kwargs)  # type: ignore[arg-type]


def summary(case: Case, given: Arguments | None = None) -> by_hand_summary.Summary:
    """The hand-written summary."""
    kwargs = arguments(case) if given is None else given
    return by_hand_summary.simulate(World.of(case.start), **kwargs)  # type: ignore[arg-type]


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


def tuned_records(run: by_hand_tuned.Trajectory) -> list[by_hand.Record]:
    """The tuned trajectory's steps in the reference records' form."""
    return [
        by_hand.Record(
            beliefs=as_beliefs(frame),
            active=tuple(
                (i, m)
                for i, m in zip(run.intentions, mismatches, strict=False)
                if m is not None
            ),
            controls=dict(zip(run.control_keys, controls, strict=False)),
            utilities=utilities,
        )
        for frame, mismatches, controls, utilities in run.steps
    ]


def same_records(
    name: str, mine: list[by_hand.Record], hand: list[by_hand.Record]
) -> int:
    """Assert that two runs' records are equal, step by step; the steps."""
    assert len(mine) == len(hand), (name, len(mine), len(hand))
    for index, (a, b) in enumerate(zip(mine, hand, strict=True)):
        assert a == b, (name, index, a, b)
    return len(mine)


def check(case: Case) -> int:
    """Assert that pugu and by_hand give the same trajectory; the number of steps."""
    return same_records(case.name, as_records(ours(case)), theirs(case))


def check_tuned(case: Case) -> int:
    """Assert that pugu and the tuned baseline give the same trajectory."""
    return same_records(case.name, as_records(ours(case)), tuned_records(tuned(case)))


Outcome = tuple[object, ...]


def outcome(run: Simulation) -> Outcome:
    """Pugu's summary as plain data, to compare with `summary_outcome`."""
    return (
        run.steps,
        run.ending.value,
        run.utility,
        tuple((e.step, e.motive, e.key, e.value) for e in run.negative),
        run.achieved,
        {(p.kind, p.ident): dict(p.attrs) for p in run.final.percepts.items},
        {b.key: (b.veracity, dict(b.attrs)) for b in run.final.beliefs},
    )


def summary_outcome(run: by_hand_summary.Summary) -> Outcome:
    """The hand-written summary as plain data."""
    return (
        run.steps,
        run.ending,
        run.utility,
        run.negative,
        run.achieved,
        run.final.values(),
        as_beliefs(run.beliefs),
    )


def check_summary(case: Case) -> int:
    """Assert that pugu's `simulate` and the summary baseline agree; the states."""
    run = ours_summary(case)
    mine, hand = outcome(run), summary_outcome(summary(case))
    assert mine == hand, (case.name, mine, hand)
    return run.steps


@dataclass(frozen=True, slots=True)
class Row:
    """One case's figures."""

    name: str
    steps: int
    timing: Timing


CONTENDERS = ("by hand", "tuned", "summary", "pugu trajectory", "pugu simulate")
"""The contenders' names, in the order of `Row.timing`."""


def run(rounds: int = 7) -> list[Row]:
    """Check and time every case."""
    rows: list[Row] = []
    for case in cases():
        steps = check(case)
        assert check_tuned(case) == steps and check_summary(case) == steps
        given = arguments(case)
        functions = (
            partial(theirs, case, given),
            partial(tuned, case, given),
            partial(summary, case, given),
            partial(ours, case),
            partial(ours_summary, case),
        )
        timing = compare(list(zip(CONTENDERS, functions, strict=True)), rounds=rounds)
        rows.append(Row(case.name, steps, timing))
    return rows
