"""What holds at each plan's end in ``pugu plan --json`` and ``--detail`` (issue 19).

Each plan says which top-level goals hold at its end (``goals_held``,
``goals_unmet``), which a motion plan achieved and a later one undid
(``goals_undone``) and how many simulated states had negative utility
(``negative_states``). The undoing is shown on a line world written here:
a robot on a line that must be at two places at once, so every plan that
goes to both undoes the first; being left of 0 costs 1 a state.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from helpers import TWO_PLACES

from pugu.cli import main

AT_P1 = "(at ^id (R1 P1))"
AT_P2 = "(at ^id (R1 P2))"
AT = {"P1": AT_P1, "P2": AT_P2}


def expected(places: list[str]) -> dict[str, Any]:
    """What holds at the end of a plan that drives to `places` in turn.

    The robot ends at the last place, so only that goal holds; the other
    was undone if the plan went there. Each drive to or from P2 (at -2)
    spends two states left of 0 (x = -1 and x = -2), at -1 each; the others
    stay right of it (P1 is at 3, the start at 0).
    """
    last = places[-1]
    other = "P2" if last == "P1" else "P1"
    legs = zip(["start", *places], places, strict=False)
    return {
        "goals_held": [AT[last]],
        "goals_unmet": [AT[other]],
        "goals_undone": [AT[other]] if other in places else [],
        "negative_states": sum(2 for leg in legs if "P2" in leg),
    }


def two_places(folder: Path) -> Path:
    path = folder / "two-places.pug"
    path.write_text(TWO_PLACES, encoding="utf-8")
    return path


def plan_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, Any]:
    capsys.readouterr()
    code = main(["plan", *args, "--json"])
    data: dict[str, Any] = json.loads(capsys.readouterr().out)
    assert code in (0, 1)
    return data


def places(plan: dict[str, Any]) -> list[str]:
    """The places a plan drives to, in order (each motion plan is one go)."""
    return [m["target"].split()[-1].rstrip(")") for m in plan["motion_plans"]]


OUTCOME = ("goals_held", "goals_unmet", "goals_undone", "negative_states")


def test_a_goal_achieved_then_undone_is_reported_in_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = plan_json(capsys, str(two_places(tmp_path)))
    assert data["status"] == "partial"  # no plan can hold both goals
    assert data["plans"]
    for plan in data["plans"]:
        assert {k: plan[k] for k in OUTCOME} == expected(places(plan)), places(plan)
        assert plan["complete"] is False
        final = set(plan["tree"]["final"])
        assert all(g in final for g in plan["goals_held"])
        assert not any(g in final for g in plan["goals_unmet"])
    # a plan that goes to both places undoes the first goal it achieved
    assert any(plan["goals_undone"] for plan in data["plans"])


def test_the_expected_outcomes_of_the_line_world() -> None:
    there_and_back = expected(["P1", "P2"])
    assert there_and_back["goals_held"] == [AT_P2]
    assert there_and_back["goals_undone"] == [AT_P1]
    assert there_and_back["negative_states"] == 2
    assert expected(["P1"])["goals_undone"] == []
    assert expected(["P1"])["negative_states"] == 0
    assert expected(["P2", "P1", "P2"])["negative_states"] == 6


def test_detail_says_what_holds_at_each_plans_end(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    capsys.readouterr()
    assert main(["plan", str(two_places(tmp_path)), "--detail"]) == 1
    blocks = capsys.readouterr().out.split("\n\n")[:-1]  # then the summary
    assert blocks
    for block in blocks:
        lines = block.splitlines()
        visited = [x.split("((go R1 ")[1].split(")")[0] for x in lines if "Mplan:" in x]
        want = expected(visited)
        final = max(i for i, line in enumerate(lines) if line.startswith("Final:"))
        outcome = [f"Held:    ({''.join(want['goals_held'])})"]
        outcome.append(f"Unmet:   ({''.join(want['goals_unmet'])})")
        if want["goals_undone"]:
            undone = "".join(want["goals_undone"])
            outcome.append(f"Undone:  ({undone})  ; achieved, then undone")
        negative = want["negative_states"]
        outcome.append(
            f"Utility: {negative} states with negative utility"
            if negative
            else "Utility: no state with negative utility"
        )
        assert lines[final + 1 :] == outcome, block


def test_detail_of_a_solved_plan_without_negative_utility(
    capsys: pytest.CaptureFixture[str],
) -> None:
    capsys.readouterr()
    assert main(["plan", "rover/navigation", "--detail"]) == 0
    out = capsys.readouterr().out
    assert "Held:    ((robot-at ^id (R1 O1)))\nUtility: no state with negative" in out
    assert "Unmet:" not in out and "Undone:" not in out


def test_the_default_text_has_no_outcome_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    capsys.readouterr()
    main(["plan", str(two_places(tmp_path))])
    out = capsys.readouterr().out
    assert "Held:" not in out and "Undone:" not in out and "Utility:" not in out


@pytest.mark.parametrize(
    ("scenario", "goals"),
    [
        ("rover/navigation", ["(robot-at ^id (R1 O1))"]),
        ("rover/obstacles", ["(robot-at ^id (R1 O3))"]),
        ("rover/delivery", ["(sensor-at ^id (S1 O1))"]),
    ],
)
def test_shipped_scenarios_plans_hold_their_goals(
    capsys: pytest.CaptureFixture[str], scenario: str, goals: list[str]
) -> None:
    data = plan_json(capsys, scenario)
    assert data["status"] == "solved"
    best = data["plans"][0]
    assert best["tree"]["goals"] == goals
    assert best["goals_held"] == goals
    assert best["goals_unmet"] == [] and best["goals_undone"] == []
    assert best["negative_states"] == 0
    for field in ("rank", "complete", "average_utility", "utility", "steps", "tree"):
        assert field in best  # every field of version 1 is kept


def test_selection_plans_hold_both_deliveries(
    capsys: pytest.CaptureFixture[str],
) -> None:
    data = plan_json(capsys, "rover/selection")
    assert data["status"] == "solved" and data["plans"]
    for plan in data["plans"]:
        assert plan["complete"] is True
        assert sorted(plan["goals_held"]) == sorted(plan["tree"]["goals"])
        assert plan["goals_unmet"] == [] and plan["goals_undone"] == []
        assert plan["negative_states"] == 0


def test_a_colliding_plan_counts_its_states_with_negative_utility(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # without supporting intentions, (move-to R1 O3) drives through O1 (-20 a state)
    data = plan_json(capsys, "rover/obstacles", "--set", "max-supporting-intentions=0")
    (plan,) = data["plans"]
    assert plan["goals_held"] == ["(robot-at ^id (R1 O3))"]
    assert plan["negative_states"] == 10
    assert plan["utility"] == 10 - 20 * plan["negative_states"]


def test_the_trace_ranking_says_the_same_as_json(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = tmp_path / "plan.jsonl"
    data = plan_json(capsys, str(two_places(tmp_path)), "--trace", str(trace))
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    (ranking,) = [e for e in events if e["event"] == "ranking"]
    assert [{k: p[k] for k in OUTCOME} for p in ranking["plans"]] == [
        {k: p[k] for k in OUTCOME} for p in data["plans"]
    ]


def test_table_3_and_json_mark_forward_chaining(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The pick-and-put Sussman anomaly is solved by the fallback: it says so."""
    data = plan_json(capsys, "blocks-hand/sussman")
    tree = data["plans"][0]["tree"]
    marks = []
    while tree is not None:
        marks.append(tree["forward"])
        tree = tree["right"]
    assert marks == [True] * 6  # six actions, each chosen by forward chaining
    capsys.readouterr()
    assert main(["plan", "blocks-hand/sussman"]) == 0
    out = capsys.readouterr().out
    assert out.count("  ; by forward chaining") == 6
    capsys.readouterr()
    assert main(["plan", "rover/selection"]) == 0
    assert "forward chaining" not in capsys.readouterr().out
