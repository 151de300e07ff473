"""Failures that say why (issue 24): each message as golden data, and each behaviour.

``golden/clear-answers/NAME.txt`` holds what a command prints on standard
error for one case (`CASES`), and its exit code on the first line; for a
``json-`` case, also its standard output (the version replaced). The
scenarios are written into a temporary folder, the command runs from there,
so messages name files relatively. Refresh with ``pytest --update-golden``.
"""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest
from helpers import TWO_PLACES, misspelt_vacuum, rover_copy

from pugu.cli import main

GOLDEN = Path(__file__).parent / "golden" / "clear-answers"

UNREACHABLE = "(approaching ^id (R1 O1))"
"""A goal no skill targets: the avoid skills aim at its negation."""


AT_60 = "^distance 3.0 ^angle 60.0"
AHEAD = "^distance 3.0 ^angle 0.0"
"""Navigation's target, and the same straight ahead (move-to applies at once)."""

HELD = "^distance 0.0 ^angle 0.0 ^radius 0.05 ^held 1.0"
FAR = "^distance 2.0 ^angle 0.0 ^radius 0.05 ^held 0.0"
"""Delivery's sensor, held; and the same on the ground, out of reach."""


def two_places(folder: Path) -> Path:
    path = folder / "two-places.pug"
    path.write_text(TWO_PLACES, encoding="utf-8")
    return path


Case = Callable[[Path], list[str]]

CASES: dict[str, Case] = {
    "plan-no-skill": lambda f: [
        "plan",
        rover_copy(f, "navigation", UNREACHABLE).name,
    ],
    "plan-conditions": lambda f: [
        "plan",
        rover_copy(f, "navigation").name,
        "--set",
        "max-motion-plans=1",
    ],
    "plan-partial": lambda f: ["plan", two_places(f).name],
    "plan-elements": lambda f: [
        "plan",
        rover_copy(f, "navigation", "(sensor-at ^id (S1 O1))").name,
    ],
    "plan-unreached": lambda f: [
        "plan",
        rover_copy(f, "navigation", percepts=(AT_60, AHEAD)).name,
        "--set",
        "step-limit=5",
    ],
    "plan-limit": lambda f: ["plan", "rover/selection", "--set", "node-limit=2"],
    "plan-warnings": lambda f: ["plan", misspelt_vacuum(f).name],
    "simulate-unknown-entity": lambda f: [
        "simulate",
        "rover/obstacles",
        "--intention",
        "(move-to R1 O9)",
    ],
    "simulate-wrong-type": lambda f: [
        "simulate",
        "rover/obstacles",
        "--intention",
        "(move-to O1 R1)",
    ],
    "simulate-no-change": lambda f: [
        "simulate",
        "rover/delivery",
        "--intention",
        "(deposit R1 S1 O1)",
    ],
    "simulate-tests-fail": lambda f: [
        "simulate",
        rover_copy(f, "delivery", percepts=(HELD, FAR)).name,
        "--intention",
        "(grasp R1 S1)",
    ],
    "simulate-unknown-skill": lambda f: [
        "simulate",
        "rover/obstacles",
        "--intention",
        "(move-too R1 O1)",
    ],
    "json-error": lambda f: [
        "simulate",
        "rover/obstacles",
        "--intention",
        "(move-to R1 O9)",
        "--json",
    ],
    "json-located-error": lambda f: [
        "plan",
        rover_copy(f, "navigation", "(robot-att ^id (R1 O1))").name,
        "--json",
    ],
    "scenario-near-miss": lambda f: ["plan", "rover/obstacels"],
    "setting-near-miss": lambda f: [
        "plan",
        "rover/navigation",
        "--set",
        "max_solutions=2",
    ],
}


def run(capsys: pytest.CaptureFixture[str], args: list[str]) -> tuple[int, str, str]:
    capsys.readouterr()
    code = main(args)
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return code, out, err


@pytest.mark.parametrize("name", sorted(CASES))
def test_message_matches_golden(
    name: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    update_golden: bool,
) -> None:
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, CASES[name](tmp_path))
    text = f"exit {code}\n{err}"
    if name.startswith("json-"):
        body = json.loads(out)
        body["pugu_version"] = "VERSION"
        text += "--- standard output\n" + json.dumps(body, indent=2, sort_keys=True)
        text += "\n"
    golden = GOLDEN / f"{name}.txt"
    if update_golden:
        golden.parent.mkdir(parents=True, exist_ok=True)
        golden.write_text(text, encoding="utf-8")
    assert golden.exists(), f"no golden file {golden.name}; run --update-golden"
    assert text == golden.read_text(encoding="utf-8")


# -- pugu plan: why no plan, which goals a partial plan misses ------------------


def test_no_plan_names_the_goal_with_no_skill_and_the_explanation(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = rover_copy(tmp_path, "navigation", UNREACHABLE)
    code, out, err = run(capsys, ["plan", str(path)])
    assert code == 1
    # standard output is what it was: the status line alone
    assert out.startswith("status: no_plan;") and out.count("\n") == 1
    lines = err.splitlines()
    assert len(lines) == 2
    assert UNREACHABLE in lines[0] and "no skill has a :target" in lines[0]
    assert "--trace run.jsonl" in lines[1] and "pugu explain run.jsonl" in lines[1]


def test_no_plan_names_the_unmet_condition_and_the_limit(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = rover_copy(tmp_path, "navigation")
    args = ["plan", str(path), "--set", "max-motion-plans=1"]
    code, _, err = run(capsys, args)
    assert code == 1
    assert "needs (robot-oblique ^id (R1 O1)) first" in err
    assert "max-motion-plans 1" in err


def test_a_partial_plan_names_the_goals_it_misses(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, err = run(capsys, ["plan", str(two_places(tmp_path)), "--json"])
    data = json.loads(out)
    assert code == 1 and data["status"] == "partial"
    missed = data["plans"][0]["goals_unmet"]
    assert missed and data["why"][0] == f"partial: the best plan misses {missed[0]}"
    assert err == ""  # with --json the reasons are in the object only


def test_json_gains_why_only_when_not_solved(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    _, out, _ = run(capsys, ["plan", "rover/navigation", "--json"])
    assert "why" not in json.loads(out)
    path = rover_copy(tmp_path, "navigation", UNREACHABLE)
    _, out, _ = run(capsys, ["plan", str(path), "--json"])
    why = json.loads(out)["why"]
    assert len(why) == 2 and why[0].startswith("no plan: ")


def test_a_solved_plan_prints_nothing_more(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, _, err = run(capsys, ["plan", "rover/obstacles"])
    assert code == 0 and err == ""


# -- pugu simulate: the entities of an intention, and a no_change ending ---------


@pytest.mark.parametrize(
    ("intention", "expected"),
    [
        ("(move-to R1 O9)", "unknown entity O9"),
        ("(move-to R2 O3)", "(did you mean R1?)"),
        ("(move-to O1 R1)", "O1 in (move-to O1 R1) is an object"),
        ("(grasp R1 O1)", "expected a sensor"),
    ],
)
def test_an_intention_with_a_bad_entity_is_bad_input(
    intention: str, expected: str, capsys: pytest.CaptureFixture[str]
) -> None:
    scenario = "rover/delivery" if "grasp" in intention else "rover/obstacles"
    code, out, err = run(capsys, ["simulate", scenario, "--intention", intention])
    assert code == 2 and out == ""
    assert err.startswith("error: ") and expected in err
    assert "did you mean" in err or "(one of " in err


def test_no_change_names_the_intention_and_its_first_failing_pattern(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["simulate", "rover/delivery", "--intention", "(deposit R1 S1 O1)"]
    code, _, err = run(capsys, args)
    assert code == 1
    assert err == (
        "no change: (deposit R1 S1 O1) does not apply: its :conditions pattern "
        "(robot-at ^id (?r ?o)) fails\n"
    )
    code, out, _ = run(capsys, [*args, "--json"])
    data = json.loads(out)
    assert data["ending"] == "no_change" and "(robot-at ^id (?r ?o))" in data["why"]


def test_a_run_that_moves_gives_no_reason(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["simulate", "rover/navigation", "--intention", "(turn-to-oblique R1 O1)"]
    code, out, err = run(capsys, [*args, "--json"])
    assert code == 0 and err == "" and "why" not in json.loads(out)


# -- warnings of the files loaded ------------------------------------------------


@pytest.mark.parametrize("command", ["plan", "infer", "simulate", "run", "evaluate"])
def test_commands_show_the_warnings_of_their_files_unless_quiet(
    command: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    path = rover_copy(tmp_path, "navigation").name
    with (tmp_path / "rover.pug").open("a", encoding="utf-8") as rover:
        rover.write("(functions ((unused ?x) :value ?x))\n")
    extra = ["--intention", "(move-to R1 O1)"] if command == "simulate" else []
    extra += ["--runs", "1"] if command == "evaluate" else []
    args = [command, path, *extra, "--json"]
    code, out, err = run(capsys, args)
    assert code in (0, 1)
    assert err.startswith("rover.pug:") and "warning[W206]" in err
    assert "error" not in json.loads(out)
    _, quiet_out, quiet_err = run(capsys, [*args, "--quiet"])
    assert "W206" not in quiet_err
    assert json.loads(quiet_out).keys() == json.loads(out).keys()
