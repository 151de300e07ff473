"""The drone domain: a third shipped domain, in a world frame (issue 18, item 7).

A delivery drone with absolute coordinates (not the rover's egocentric
ones), a battery it must keep (a maintenance motive and a resource), a
charging pad, delivery sites and no-fly zones. Written only in the
language; the same engines plan it, and mental simulation of the best plan
reaches every goal.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from pugu.cli import main
from pugu.domains import DOMAINS_DIR, resolve
from pugu.kb.load import load_problem
from pugu.plans import PlanStatus, TaskPlan
from pugu.task import plan_task

DRONE = DOMAINS_DIR / "drone"


def shape(plan: TaskPlan) -> list[tuple[str, ...]]:
    """Each motion plan's intentions, primary first."""
    return [tuple(i.text() for i in m.intentions) for m in plan.motion_plans]


def test_domain_is_clean_when_strict_and_canonical(
    capsys: pytest.CaptureFixture[str],
) -> None:
    files = sorted(str(p) for p in DRONE.rglob("*.pug"))
    assert len(files) == 4
    assert main(["check", "--strict", *files]) == 0
    assert main(["fmt", "--check", *files]) == 0
    assert capsys.readouterr().err == "4 files in canonical form\n"


EXPECTED = {
    "deliver": [
        ("(fly-to D1 S1)",),
        ("(drop D1 S1)",),
        ("(fly-to D1 S2)",),
        ("(drop D1 S2)",),
    ],
    "recharge-first": [
        ("(return-to D1 P1)",),
        ("(charge-for D1 S1 P1)",),
        ("(fly-to D1 S1)",),
        ("(drop D1 S1)",),
    ],
    "no-fly": [("(fly-to D1 S1)", "(detour-right D1 Z1)"), ("(drop D1 S1)",)],
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_each_scenario_plans_as_documented(name: str) -> None:
    problem = load_problem(resolve(f"drone/{name}"))
    result = plan_task(problem)
    assert result.status is PlanStatus.SOLVED
    best = result.plans[0]
    assert shape(best) == EXPECTED[name]
    assert best.utility > 0
    # Mental simulation of the plan reaches every goal, with no cycle inside
    # a no-fly zone and a battery that never runs out.
    steps = [s for m in best.motion_plans for s in m.trajectory(problem)]
    final = steps[-1].state
    threshold = problem.settings.satisfaction_threshold
    for goal in problem.goals:
        ids = tuple(str(slot.const) for slot in goal.ids)
        assert final.beliefs.veracity((goal.predicate, ids)) >= threshold
    zones = [p for p in problem.percepts if p.kind == "zone"]
    for step in steps:
        drone = step.state.percepts.get("drone", "D1")
        assert drone is not None
        x, y, battery = (float(drone.attr(a) or 0.0) for a in ("x", "y", "battery"))
        assert battery > float(problem.settings.parameter("low-battery"))
        for zone in zones:
            attrs = dict(zone.attrs)
            reach = float(attrs["radius"]) + 0.2  # the zone's and the drone's radii
            assert math.hypot(x - float(attrs["x"]), y - float(attrs["y"])) > reach


def test_a_recharge_is_needed_only_when_the_battery_is_short(
    tmp_path: Path,
) -> None:
    text = (DRONE / "scenarios" / "recharge-first.pug").read_text(encoding="utf-8")
    text = text.replace('"../drone.pug"', json.dumps(str(DRONE / "drone.pug")))
    assert "^battery 0.3" in text
    path = tmp_path / "full.pug"
    path.write_text(text.replace("^battery 0.3", "^battery 1.0"), encoding="utf-8")
    best = plan_task(load_problem(path)).plans[0]
    assert shape(best) == [("(fly-to D1 S1)",), ("(drop D1 S1)",)]


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_plans_are_deterministic(name: str, capsys: pytest.CaptureFixture[str]) -> None:
    outputs = []
    for _ in range(2):
        assert main(["plan", f"drone/{name}", "--json"]) == 0
        body = json.loads(capsys.readouterr().out)
        body.pop("stats", None)
        outputs.append(body)
    assert outputs[0] == outputs[1]
    assert outputs[0]["plans"][0]["goals_unmet"] == []


def test_simulating_the_saved_plan_replays_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["plan", "drone/no-fly", "--json"]) == 0
    plan = tmp_path / "plan.json"
    plan.write_text(capsys.readouterr().out, encoding="utf-8")
    assert main(["simulate", "drone/no-fly", "--plan", str(plan)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[:3] == [
        "1. (fly-to D1 S1)(detour-right D1 Z1): 23 states, satisfied, utility 0",
        "2. (drop D1 S1): 5 states, satisfied, utility 10",
        "plan: 2 motion plans, 28 states, utility 10, average 0.3571; every target "
        "reached",
    ]


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, object]:
    capsys.readouterr()
    assert main(["run", *args, "--json"]) == 0
    report: dict[str, object] = json.loads(capsys.readouterr().out)
    return report


@pytest.mark.parametrize(
    ("scenario", "cycles"), [("deliver", 42), ("recharge-first", 54), ("no-fly", 26)]
)
def test_the_drone_runs_closed_loop_in_its_knowledge_world(
    capsys: pytest.CaptureFixture[str], scenario: str, cycles: int
) -> None:
    report = _run(capsys, f"drone/{scenario}")
    assert report["world"] == "knowledge" and report["success"] is True
    assert (report["cycles"], report["replans"], report["violations"]) == (
        cycles,
        0,
        0,
    )
    assert report["clean"] is True


def test_a_drained_battery_makes_the_drone_replan_and_recharge(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The README's surprise: at cycle 10 the battery holds 0.4; the agent
    replans from what it perceives, recharges and still delivers both."""
    plain = _run(capsys, "drone/deliver")
    drained = _run(capsys, "drone/deliver", "--surprise", "set:D1:battery=0.4@10")
    assert drained["success"] is True and drained["clean"] is True
    assert drained["replans"] == 1 and plain["replans"] == 0
    assert isinstance(drained["cycles"], int) and isinstance(plain["cycles"], int)
    assert drained["cycles"] > plain["cycles"]  # the way back to the pad
