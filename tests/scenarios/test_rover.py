"""The paper's four scenarios end to end (paper section 5)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import intention, rover

from pugu.cli import main
from pugu.plans import PlanStatus, TaskPlan
from pugu.task import plan_task
from pugu.trace.render import render_plan

GOLDEN = Path(__file__).parent / "golden"


def shape(plan: TaskPlan) -> list[tuple[tuple[str, ...], int]]:
    """Each motion plan's intentions (primary first) and its number of states."""
    return [(tuple(i.text() for i in m.intentions), m.steps) for m in plan.motion_plans]


def test_basic_navigation_turns_then_moves() -> None:
    result = plan_task(rover("navigation"))
    assert result.status is PlanStatus.SOLVED
    (plan,) = result.plans
    assert shape(plan) == [
        (("(turn-to-oblique R1 O1)",), 33),
        (("(move-to R1 O1)",), 65),
    ]
    root = plan.root
    assert root.down is not None and root.right is None
    assert root.down.motion is not None
    assert root.down.motion.primary == intention("turn-to-oblique R1 O1")
    assert plan.utility == 10.0


@pytest.mark.parametrize("gain", [90.0, 120.0])
def test_obstacle_avoidance_swerves_on_opposite_sides(gain: float) -> None:
    result = plan_task(rover("obstacles", avoid_gain=gain))
    assert result.status is PlanStatus.SOLVED
    best = result.plans[0]
    (motion,) = best.motion_plans
    assert motion.primary == intention("move-to R1 O3")
    assert set(motion.supporting) == {
        intention("avoid-on-left R1 O1"),
        intention("avoid-on-right R1 O2"),
    }
    assert motion.negative == ()
    assert motion.steps == 86


def test_object_delivery_nests_three_motion_plans_as_down_subproblems() -> None:
    result = plan_task(rover("delivery"))
    (plan,) = result.plans
    assert shape(plan) == [
        (("(turn-to-oblique R1 O1)",), 33),
        (("(move-to R1 O1)",), 65),
        (("(deposit R1 S1 O1)",), 2),
    ]
    root = plan.root
    assert root.right is None and root.down is not None
    assert root.motion is not None and root.motion.primary.skill == "deposit"
    assert root.down.motion is not None and root.down.motion.primary.skill == "move-to"
    assert root.down.down is not None and root.down.down.motion is not None
    assert root.down.down.motion.primary.skill == "turn-to-oblique"


def test_plan_selection_prefers_delivering_s1_first() -> None:
    result = plan_task(rover("selection"))
    assert result.status is PlanStatus.SOLVED
    first, second = result.plans
    assert [len(p.motion_plans) for p in result.plans] == [6, 6]
    assert all(len(m.intentions) == 1 for p in result.plans for m in p.motion_plans)
    assert first.motion_plans[2].primary == intention("deposit R1 S1 O1")
    assert second.motion_plans[2].primary == intention("deposit R1 S2 O2")
    assert (first.steps, second.steps) == (153, 239)
    assert first.average_utility == pytest.approx(20 / 153)
    assert second.average_utility == pytest.approx(20 / 239)


@pytest.mark.parametrize("name", ["navigation", "obstacles", "delivery", "selection"])
def test_table3_rendering_matches_golden(name: str, update_golden: bool) -> None:
    problem = rover(name)
    result = plan_task(problem)
    text = (
        "\n\n".join(
            render_plan(p, problem.settings.satisfaction_threshold, True)
            for p in result.plans
        )
        + "\n"
    )
    path = GOLDEN / f"{name}.txt"
    if update_golden:
        path.write_text(text, encoding="utf-8")
    assert text == path.read_text(encoding="utf-8")


def test_unsolvable_problem_returns_no_plan_quickly(tmp_path: Path) -> None:
    from pugu.domains import DOMAINS_DIR

    scenario = tmp_path / "stuck.pug"
    scenario.write_text(
        f'(scenario stuck :knowledge ("{DOMAINS_DIR / "rover" / "rover.pug"}")'
        " :percepts ((robot ^id R1 ^radius 0.15)"
        " (object ^id O1 ^type target ^distance 3.0 ^angle 10.0 ^radius 0.4))"
        " :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))"
        " :goals ((robot-grasping ^id (R1 S9))))"
    )
    from pugu.kb.load import load_problem

    result = plan_task(load_problem(scenario))
    assert result.status is PlanStatus.NO_PLAN
    assert result.plans == ()
    assert result.stats.nodes < 10


def test_tight_node_limit_returns_plans_found_so_far() -> None:
    result = plan_task(rover("selection", node_limit=8, utility_guided=0))
    assert result.status is PlanStatus.LIMIT_REACHED
    assert result.limit == "node-limit"
    assert [p.steps for p in result.plans] == [153]


def test_motion_plan_limit_can_leave_a_partial_plan() -> None:
    result = plan_task(rover("selection", max_motion_plans=4))
    assert result.status is PlanStatus.PARTIAL
    assert result.plans and not any(p.complete for p in result.plans)
    assert all(len(p.motion_plans) <= 4 for p in result.plans)
    best = result.plans[0]
    assert [m.primary.skill for m in best.motion_plans] == [
        "turn-to-oblique",
        "move-to",
        "deposit",
    ]
    assert best.utility == 10.0


def test_plan_traces_are_identical_across_runs(tmp_path: Path) -> None:
    one, two = tmp_path / "one.jsonl", tmp_path / "two.jsonl"
    assert main(["plan", "rover/selection", "--trace", str(one)]) == 0
    assert main(["plan", "rover/selection", "--trace", str(two)]) == 0
    assert one.read_bytes() == two.read_bytes()
    events = [json.loads(line) for line in one.read_text().splitlines()]
    assert events[0]["event"] == "run_started"
    assert events[-1]["event"] == "run_finished"
    kinds = {e["event"] for e in events}
    assert kinds == {
        "run_started",
        "state",
        "simulation",
        "motion_plan",
        "task_node",
        "ranking",
        "run_finished",
    }
    assert not any("seconds" in json.dumps(e) for e in events)


def test_obstacle_trace_scores_motion_candidates(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    assert main(["plan", "rover/obstacles", "--trace", str(path)]) == 0
    events = [json.loads(line) for line in path.read_text().splitlines()]
    scored = [
        (e["intentions"], e["reached_target"], e["chosen"])
        for e in events
        if e["event"] == "motion_candidate"
    ]
    assert scored == [
        (["(move-to R1 O3)", "(avoid-on-left R1 O1)"], True, True),
        (["(move-to R1 O3)", "(avoid-on-right R1 O1)"], False, False),
        (
            ["(move-to R1 O3)", "(avoid-on-left R1 O1)", "(avoid-on-right R1 O2)"],
            True,
            True,
        ),
        (
            ["(move-to R1 O3)", "(avoid-on-left R1 O1)", "(avoid-on-left R1 O2)"],
            False,
            False,
        ),
    ]
