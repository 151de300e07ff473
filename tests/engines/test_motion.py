from __future__ import annotations

from typing import Any

import pytest
from helpers import intention, rover, start_state

from pugu.motion import Simulations, candidates, plan_motion
from pugu.simulation import simulate as engine_simulate
from pugu.task import plan_task


def test_no_simulation_runs_twice_in_one_planning_call(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    seen: list[Any] = []
    real = engine_simulate

    def counting(
        problem: Any,
        start: Any,
        intentions: Any,
        target: Any,
        achieved: Any,
        *rest: Any,
    ) -> Any:
        seen.append((start, tuple(intentions), target, frozenset(achieved)))
        return real(problem, start, intentions, target, achieved, *rest)

    monkeypatch.setattr("pugu.motion.simulate", counting)
    for name in ("obstacles", "selection"):
        seen.clear()
        result = plan_task(rover(name))
        assert len(seen) == len(set(seen)) == result.stats.simulations


def test_candidates_never_pair_opposite_avoids_on_one_obstacle() -> None:
    problem = rover("obstacles")
    source = ("approaching", ("R1", "O1"))
    alone = list(candidates(problem, source, (intention("move-to R1 O3"),)))
    assert alone == [
        intention("avoid-on-left R1 O1"),
        intention("avoid-on-right R1 O1"),
    ]
    served = (intention("move-to R1 O3"), intention("avoid-on-left R1 O1"))
    assert list(candidates(problem, source, served)) == []


def test_a_motion_plan_regenerates_its_trajectory() -> None:
    problem = rover("obstacles")
    state = start_state(problem)
    result = plan_motion(
        problem, state, intention("move-to R1 O3"), frozenset(), Simulations(problem)
    )
    plan = result.plan
    assert plan is not None
    steps = list(plan.trajectory(problem))
    assert len(steps) == plan.steps == 86
    assert steps[-1].state == plan.final
    assert sum(e.value for s in steps for e in s.utilities) == plan.utility


def test_motion_plan_fails_when_the_target_is_never_reached() -> None:
    problem = rover("navigation")
    state = start_state(problem)  # move-to's condition fails at 60 degrees
    result = plan_motion(
        problem, state, intention("move-to R1 O1"), frozenset(), Simulations(problem)
    )
    assert result.plan is None and not result.simulation.satisfied
