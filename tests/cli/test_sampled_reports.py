"""What reports say about sampled planning (issue 20): Table 3, --json, explain, plot.

Every field is additive: unsampled output has none of them.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from helpers import NOISY, TWO_PLACES, narrow_scenario, wide_scenario

from pugu.cli import main

SAMPLED = [arg for value in ("plan-samples=16", *NOISY) for arg in ("--set", value)]


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    capsys.readouterr()
    code = main(list(args))
    return code, capsys.readouterr().out


def _json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, Any]:
    code, out = _run(capsys, *args, "--json")
    assert code == 0, out
    data: dict[str, Any] = json.loads(out)
    return data


def test_table_3_gives_the_expected_utility_and_its_spread(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(narrow_scenario(tmp_path))
    code, plain = _run(capsys, "plan", path)
    assert code == 0
    assert "Sampled" not in plain and "sampled" not in plain
    code, sampled = _run(capsys, "plan", path, *SAMPLED)
    assert code == 0
    lines = sampled.splitlines()
    assert lines[1].startswith("Sampled: average utility expected 0.12")
    assert lines[1].endswith("over 16 sampled futures")
    mplan = next(line for line in lines if line.startswith("Mplan:"))
    assert "(avoid-on-right R1 O1))  ; expected 0.12" in mplan
    assert "sampled states" in lines[-1]


def test_risk_and_the_risk_score_are_printed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(narrow_scenario(tmp_path))
    args = ["--set", "max-supporting-intentions=0", "--set", "plan-risk=1"]
    code, out = _run(capsys, "plan", path, *SAMPLED, *args)
    assert code == 0
    assert "; score " in out and "(plan-risk 1)" in out
    risk = next(line for line in out.splitlines() if line.startswith("Risk:"))
    assert risk.startswith("Risk:    (approaching ^id (R1 O1)) costs utility in ")
    assert risk.endswith(" of 16 sampled futures")


def test_json_gives_samples_per_plan_and_motion_plan_only_when_sampled(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(narrow_scenario(tmp_path))
    plain = _json(capsys, "plan", path)
    assert "samples" not in json.dumps(plain)
    assert "plan_samples" not in plain["settings"]
    assert "sampled_states" not in plain["stats"]
    data = _json(capsys, "plan", path, *SAMPLED)
    plan = data["plans"][0]
    figures = plan["samples"]
    assert figures["samples"] == 16 and figures["satisfied"] == 16
    assert figures["expected_average_utility"] == figures["score"]
    assert figures["average_utility_sd"] >= 0
    assert plan["motion_plans"][0]["samples"] == figures  # one motion plan
    assert data["stats"]["sampled_states"] > data["stats"]["simulated_states"]
    assert data["settings"]["plan_samples"] == 16


def test_explain_says_an_intention_was_added_because_of_risk(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(narrow_scenario(tmp_path))
    trace = tmp_path / "sampled.jsonl"  # validated by the conftest fixture
    code, _ = _run(capsys, "plan", path, *SAMPLED, "--trace", str(trace))
    assert code == 0
    kinds = [json.loads(line)["event"] for line in trace.read_text().splitlines()]
    assert "samples" in kinds
    code, out = _run(capsys, "explain", str(trace))
    assert code == 0
    added = next(line for line in out.splitlines() if "was added" in line)
    assert added.startswith(
        "  (avoid-on-right R1 O1) was added to repair the risk of "
        "(approaching ^id (R1 O1)): negative utility in "
    )
    assert "of 16 sampled futures of the run of (move-to R1 O2)" in added
    assert added.endswith("though not in its deterministic run")
    assert "over 16 sampled futures" in out  # each alternative's figures
    plain = tmp_path / "plain.jsonl"
    _run(capsys, "plan", path, "--trace", str(plain))
    assert '"samples"' not in plain.read_text()
    _, unsampled = _run(capsys, "explain", str(plain))
    assert "sampled" not in unsampled


def test_explain_says_a_plan_was_preferred_because_of_risk(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(wide_scenario(tmp_path))
    trace = tmp_path / "wide.jsonl"
    args = ["--trace", str(trace), "--trace-level", "plan"]
    assert _run(capsys, "plan", path, *SAMPLED, *args)[0] == 0
    code, out = _run(capsys, "explain", str(trace))
    assert code == 0
    added = next(line for line in out.splitlines() if "wide-on-left R1 O1) was" in line)
    assert added.endswith(
        "; preferred to (avoid-on-left R1 O1) because of risk: "
        "(approaching ^id (R1 O1)) in 1 of its 16 sampled futures"
    )


def test_explain_ranks_sampled_plans_by_their_score(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "two-places.pug"
    path.write_text(TWO_PLACES, encoding="utf-8")
    trace = tmp_path / "two.jsonl"
    args = ["--set", "plan-samples=2", "--trace", str(trace)]
    assert _run(capsys, "plan", str(path), *args)[0] == 1  # goals left unmet
    _, out = _run(capsys, "explain", str(trace))
    assert "plan 1 ranks above plan 2: a higher score in its sampled futures" in out
    plain = tmp_path / "plain.jsonl"
    _run(capsys, "plan", str(path), "--trace", str(plain))
    _, unsampled = _run(capsys, "explain", str(plain))
    assert "plan 1 ranks above plan 2: higher average utility" in unsampled


def test_plot_draws_a_fan_of_sampled_futures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(narrow_scenario(tmp_path))
    picture = tmp_path / "fan.png"
    data = _json(
        capsys, "plot", path, "--samples", "6", *SAMPLED[2:], "-o", str(picture)
    )
    assert picture.stat().st_size > 0
    assert len(data["samples"]) == 6
    assert all(run["states"] > 1 for run in data["samples"])
    code, out = _run(capsys, "plot", path, "-o", str(picture))
    assert code == 0 and "sampled" not in out


def test_plot_samples_needs_a_planned_scenario(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(narrow_scenario(tmp_path))
    assert main(["plot", path, "--samples", "3", "--series"]) == 2
    assert "--samples draws the sampled futures" in capsys.readouterr().err


def test_a_tie_on_the_sampled_score_is_worded_as_such() -> None:
    """Sampled plans are compared by their score first: a tie is on that
    score, not on the average utility (found in review)."""
    from pugu.explain.answers import Comparison
    from pugu.explain.render import comparison_text

    tie = Comparison(
        winner=1, loser=2, criterion="states", winner_value=20, loser_value=30
    )
    assert comparison_text(tie).startswith(
        "plan 1 ranks above plan 2: equal average utility and fewer states"
    )
    sampled = Comparison(
        winner=1,
        loser=2,
        criterion="states",
        winner_value=20,
        loser_value=30,
        sampled=True,
    )
    assert comparison_text(sampled) == (
        "plan 1 ranks above plan 2: equal sampled score and fewer states (20 "
        "against 30)"
    )
