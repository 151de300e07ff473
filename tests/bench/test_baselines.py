"""The hand-written baselines of `benchmarks/` equal pugu, value for value.

The benchmark times them only after the same checks (issue 17); these run
them on every shipped rover scenario's motion plans, the benchmark's own
trajectories, a run that ends with nothing changing, and seeded scenes.
"""

from __future__ import annotations

import math

import pytest

from benchmarks import by_hand_world, inference, simulation
from benchmarks.scenes import rover_problem, scene
from pugu.domains import resolve
from pugu.kb.load import load_problem
from pugu.mind.intentions import Intention
from pugu.processing import initial_percepts

CASES = simulation.cases() + simulation.plan_cases()


def _still_case() -> simulation.Case:
    """move-to from basic navigation's start: not oblique yet, so nothing moves."""
    problem = load_problem(resolve("rover/navigation"))
    move = (Intention("move-to", ("R1", "O1")),)
    return simulation.Case("still", problem, initial_percepts(problem), move)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_tuned_trajectory_equals_pugus(case: simulation.Case) -> None:
    assert simulation.check_tuned(case) == simulation.check(case)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_the_summary_equals_pugus_simulate(case: simulation.Case) -> None:
    assert simulation.check_summary(case) == len(simulation.ours(case))


def test_a_run_that_ends_still_ends_alike() -> None:
    case = _still_case()
    assert simulation.ours_summary(case).ending.value == "no_change"
    assert simulation.check_tuned(case) == simulation.check_summary(case) >= 1


def test_a_difference_of_one_ulp_is_caught() -> None:
    case = simulation.cases()[0]
    run = simulation.tuned(case)
    table = run.steps[-1][0][by_hand_world.AT]
    pair, (veracity, distance) = next(iter(table.items()))
    table[pair] = (math.nextafter(veracity, 0.0), distance)
    with pytest.raises(AssertionError):
        simulation.same_records(
            case.name,
            simulation.as_records(simulation.ours(case)),
            simulation.tuned_records(run),
        )


def test_a_different_final_state_is_caught() -> None:
    case = simulation.cases()[2]
    hand = simulation.summary(case)
    hand.final.objects[0].angle = math.nextafter(hand.final.objects[0].angle, 0.0)
    mine = simulation.outcome(simulation.ours_summary(case))
    assert mine != simulation.summary_outcome(hand)


@pytest.mark.parametrize("size", [10, 100, 1_000])
def test_the_tuple_closure_equals_pugus_inference(size: int) -> None:
    problem, percepts = rover_problem(), scene(size)
    assert inference.check(problem, percepts, with_reference=False) > size
    tuned = by_hand_world.closure(by_hand_world.World.of(percepts))
    assert by_hand_world.as_beliefs(tuned) == inference.as_table(
        inference.ours(problem, percepts)
    )
