"""Sampled mental simulation (issue 20): distributions, seeds, expected utility."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import pytest
from helpers import (
    NOISY,
    drifting_scenario,
    intention,
    narrow_scenario,
    primary_target,
    rover,
    start_state,
    wide_scenario,
)

from pugu.cycle import runner
from pugu.errors import PugEvaluationError
from pugu.execution.worlds import planning_for
from pugu.kb.load import Problem, load_problem
from pugu.kb.model import Spread
from pugu.processing import Processing
from pugu.sampling import Sampler, SampleStats, combined
from pugu.settings import Settings
from pugu.simulation import sample_futures, sampled_trajectory, summarize, trajectory
from pugu.task import plan_task
from pugu.world.noise import DEFAULT


def _load(path: Path, *sets: str) -> Problem:
    pairs = [(name, value) for name, _, value in (s.partition("=") for s in sets)]
    return load_problem(path, pairs)


def _futures(problem: Problem, *texts: str) -> SampleStats:
    intentions = [intention(t) for t in texts]
    target = primary_target(problem, intentions[0])
    start = start_state(problem).percepts
    return sample_futures(problem, start, intentions, target)


def _states(problem: Problem) -> list[object]:
    intentions = [intention("move-to R1 O1")]
    target = primary_target(problem, intentions[0])
    start = start_state(problem).percepts
    return [s.state.percepts for s in trajectory(problem, start, intentions, target)]


@pytest.mark.parametrize("drift", ["(gaussian 0.0 0.3)", "(uniform -0.3 0.3)"])
def test_a_distribution_gives_its_nominal_value_when_unsampled(
    tmp_path: Path, drift: str
) -> None:
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    nominal = _load(drifting_scenario(tmp_path / "a", drift))
    plain = _load(drifting_scenario(tmp_path / "b", "0.0"))
    assert _states(nominal) == _states(plain)
    one, two = plan_task(nominal), plan_task(plain)
    assert [p.average_utility for p in one.plans] == [
        p.average_utility for p in two.plans
    ]
    assert one.plans[0].samples is None


def test_sampled_futures_are_reproducible_from_plan_seed(tmp_path: Path) -> None:
    path = drifting_scenario(tmp_path, "(gaussian 0.0 2.0)")
    problem = _load(path, "plan-samples=4")
    first = _futures(problem, "move-to R1 O1")
    assert first == _futures(_load(path, "plan-samples=4"), "move-to R1 O1")
    other = _futures(_load(path, "plan-samples=4", "plan-seed=9"), "move-to R1 O1")
    assert other.averages != first.averages


def test_future_j_does_not_depend_on_how_many_are_drawn(tmp_path: Path) -> None:
    path = drifting_scenario(tmp_path, "(gaussian 0.0 2.0)")
    four = _futures(_load(path, "plan-samples=4"), "move-to R1 O1")
    two = _futures(_load(path, "plan-samples=2"), "move-to R1 O1")
    assert four.averages[:2] == two.averages
    assert four.steps[:2] == two.steps


def test_one_sample_is_one_sampled_run(tmp_path: Path) -> None:
    path = drifting_scenario(tmp_path, "(uniform -3.0 3.0)")
    problem = _load(path, "plan-samples=1")
    stats = _futures(problem, "move-to R1 O1")
    primary = intention("move-to R1 O1")
    target = primary_target(problem, primary)
    start = start_state(problem).percepts
    steps = sampled_trajectory(problem, start, [primary], target, 0)
    run = summarize(problem, steps, start, [primary], target)
    assert stats.count == 1
    assert stats.averages == (run.average_utility,)
    assert stats.steps == (run.steps,)
    assert stats.spread == 0.0
    nominal = _states(problem)
    assert [
        s.state.percepts
        for s in sampled_trajectory(problem, start, [primary], target, 0)
    ] != nominal


def _constant(value: float) -> object:
    return lambda env, mismatch: value


def test_draws_follow_their_distribution() -> None:
    sampler = Sampler(Settings(), 0)
    gauss = Spread("gaussian", _constant(2.0), _constant(0.5))  # type: ignore[arg-type]
    draws = [sampler.draw(gauss, {}, 0.0) for _ in range(4000)]
    mean = math.fsum(draws) / len(draws)
    sd = math.sqrt(math.fsum((d - mean) ** 2 for d in draws) / len(draws))
    assert abs(mean - 2.0) < 0.05 and abs(sd - 0.5) < 0.05
    uniform = Spread("uniform", _constant(-1.0), _constant(3.0))  # type: ignore[arg-type]
    values = [sampler.draw(uniform, {}, 0.0) for _ in range(2000)]
    assert min(values) >= -1.0 and max(values) <= 3.0
    assert abs(math.fsum(values) / len(values) - 1.0) < 0.1
    exact = Spread("gaussian", _constant(2.0), _constant(0.0))  # type: ignore[arg-type]
    assert sampler.draw(exact, {}, 0.0) == 2.0


@pytest.mark.parametrize(
    ("kind", "first", "second", "words"),
    [
        ("gaussian", 0.0, -1.0, "standard deviation -1.0"),
        ("uniform", 2.0, 1.0, "bounds 2.0 and 1.0"),
    ],
)
def test_a_bad_distribution_is_an_evaluation_error(
    kind: str, first: float, second: float, words: str
) -> None:
    spread = Spread(kind, _constant(first), _constant(second))  # type: ignore[arg-type]
    with pytest.raises(PugEvaluationError, match=words):
        Sampler(Settings(), 0).draw(spread, {}, 0.0)


def test_the_fast_tier_declines_a_sampled_run() -> None:
    problem = rover("obstacles")
    intentions = (intention("move-to R1 O3"),)
    assert runner(Processing.of(problem, intentions)) is not None
    sampled = Processing.of(problem, intentions, Sampler(problem.settings, 0))
    assert runner(sampled) is None


def test_planning_adds_a_supporting_intention_for_risk(tmp_path: Path) -> None:
    path = narrow_scenario(tmp_path)
    deterministic = plan_task(_load(path)).plans[0]
    assert [i.text() for i in deterministic.motion_plans[0].intentions] == [
        "(move-to R1 O2)"
    ]
    assert not deterministic.motion_plans[0].negative  # no collision predicted
    problem = _load(path, "plan-samples=16", *NOISY)
    risky = _futures(problem, "move-to R1 O2")
    assert dict(risky.negative).get("(approaching ^id (R1 O1))", 0) > 0
    sampled = plan_task(problem).plans[0]
    motion = sampled.motion_plans[0]
    assert [i.text() for i in motion.intentions] == [
        "(move-to R1 O2)",
        "(avoid-on-right R1 O1)",
    ]
    # ranked by expected average utility: the deterministic choice scores
    # higher without noise and lower in the sampled futures
    assert deterministic.average_utility > sampled.average_utility
    assert motion.samples is not None and motion.samples.negative == ()
    assert motion.samples.mean > risky.mean


def test_the_risk_score_is_the_mean_minus_k_deviations(tmp_path: Path) -> None:
    path = narrow_scenario(tmp_path)
    plain = _futures(_load(path, "plan-samples=8", *NOISY), "move-to R1 O2")
    risky = _futures(
        _load(path, "plan-samples=8", "plan-risk=2", *NOISY), "move-to R1 O2"
    )
    assert plain.score == plain.mean
    assert plain.spread > 0
    assert risky.averages == plain.averages
    assert risky.score == pytest.approx(plain.mean - 2 * plain.spread)


def test_a_task_plan_joins_future_j_of_each_motion_plan() -> None:
    one = SampleStats(
        averages=(1.0, 0.5),
        utilities=(10.0, 5.0),
        steps=(10, 10),
        reached=(True, False),
        costly=(frozenset(), frozenset({"(a)"})),
    )
    two = SampleStats(
        averages=(0.0, -1.0),
        utilities=(0.0, -20.0),
        steps=(10, 20),
        reached=(False, True),
        costly=(frozenset({"(a)", "(b)"}), frozenset()),
    )
    joined = combined([one, two])
    assert joined.utilities == (10.0, -15.0)
    assert joined.averages == (0.5, -0.5)
    # each future misses one of the two targets, so none reaches both (each
    # motion plan alone reaches in 1 of 2); (a) costs in future 1 of the first
    # and future 0 of the second: in both futures of the plan
    assert joined.reached == (False, False) and joined.satisfied == 0
    assert joined.costly == (frozenset({"(a)", "(b)"}), frozenset({"(a)"}))
    assert joined.negative == (("(a)", 2), ("(b)", 1))
    assert (one.satisfied, two.satisfied) == (1, 1)
    assert one.negative == (("(a)", 1),)


def test_a_run_in_a_world_plans_for_its_seed_and_noise() -> None:
    problem = rover("obstacles")
    assert planning_for(problem, DEFAULT, 7) is problem  # unsampled: unchanged
    sampled = rover("obstacles", plan_samples=4)
    settings = planning_for(sampled, DEFAULT, 7).settings
    assert settings.plan_seed == 7
    assert (settings.plan_act_noise, settings.plan_dist_noise) == (0.02, 0.01)
    assert settings.plan_angle_noise == 0.5
    own = rover("obstacles", plan_samples=4, plan_act_noise=0.1, plan_seed=3)
    kept = planning_for(own, DEFAULT, 7).settings
    assert (kept.plan_seed, kept.plan_act_noise, kept.plan_dist_noise) == (10, 0.1, 0.0)


def test_unsampled_planning_keeps_every_figure(tmp_path: Path) -> None:
    problem = rover("obstacles")
    again = replace(problem, settings=replace(problem.settings, plan_seed=5))
    one, two = plan_task(problem), plan_task(again)
    assert one.plans == two.plans
    assert one.stats.sampled_states == two.stats.sampled_states == 0
    assert one.stats.simulated_states == two.stats.simulated_states


def test_a_plan_is_preferred_because_of_risk(tmp_path: Path) -> None:
    path = wide_scenario(tmp_path)
    plain = plan_task(_load(path)).plans[0].motion_plans[0]
    assert [i.text() for i in plain.supporting] == [
        "(avoid-on-left R1 O1)",
        "(avoid-on-right R1 O2)",
    ]  # the paper's plan: as good as the wide one without noise, earlier skill
    sampled = plan_task(_load(path, "plan-samples=16", *NOISY)).plans[0]
    motion = sampled.motion_plans[0]
    assert [i.text() for i in motion.supporting] == [
        "(avoid-on-right R1 O2)",
        "(avoid-wide-on-left R1 O1)",
    ]
    assert motion.steps == plain.steps and motion.utility == plain.utility
    assert motion.samples is not None and motion.samples.negative == ()
