from __future__ import annotations

import dataclasses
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


def _plans_with_kept(problem: Any, kept: int, monkeypatch: pytest.MonkeyPatch) -> Any:
    """The plans and counts with `kept` trajectories at most, and the most kept."""
    settings = dataclasses.replace(problem.settings, kept_trajectories=kept)
    problem = dataclasses.replace(problem, settings=settings)
    most: list[int] = [0]
    real = Simulations._keep

    def spy(self: Simulations, key: Any, steps: Any) -> None:
        real(self, key, steps)
        most[0] = max(most[0], len(self.trajectories))

    monkeypatch.setattr(Simulations, "_keep", spy)
    result = plan_task(problem)
    monkeypatch.undo()
    plans = [
        [(m.intentions, m.steps, m.utility, m.final) for m in p.motion_plans]
        for p in result.plans
    ]
    stats = dataclasses.replace(result.stats, seconds=0.0)
    return (result.status, plans, stats), most[0]


def test_kept_trajectories_are_bounded_and_change_no_plan(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    problem = rover("obstacles")  # the repair simulates five sets
    unbounded, most = _plans_with_kept(problem, 1_000_000, monkeypatch)
    assert most == 5  # every run kept: the bounds below drop some
    for kept in (0, 1, 2):
        plans, held = _plans_with_kept(problem, kept, monkeypatch)
        assert held == kept
        assert plans == unbounded
