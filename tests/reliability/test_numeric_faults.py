"""Numeric faults during inference and simulation: located errors, never NaN.

Division by zero, domain errors, overflow, NaN and infinity raise an
evaluation error (exit 2) that names the rule, its bindings and, in a
simulation, the step; nothing non-finite reaches a utility, a ranking or a
JSON output (docs/reliability.md, "Numeric faults").
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import faulty_scenario as problem

from pugu.cli import main
from pugu.domains import DOMAINS_DIR


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    assert "internal error" not in err and "Traceback" not in err
    return code, out, err


def error_only(out: str) -> bool:
    """Whether standard output holds no result: nothing, or ``--json``'s error."""
    if not out:
        return True
    body = json.loads(out)
    return set(body) == {"error", "schema_version", "pugu_version"} and (
        body["error"]["code"] is None
    )


def simulate(capsys: pytest.CaptureFixture[str], path: Path, *more: str) -> tuple:  # type: ignore[type-arg]
    return run(capsys, "simulate", str(path), "--intention", "(go R1 O1)", *more)


FAULTS = [
    ("(/ ?d (- ?d ?d))", "(/ 5.0 0.0): division by zero"),
    ("(sqrt (- 0.0 ?d))", "(sqrt -5.0): math domain error"),
    ("(asin (+ 1.1 (* 0.0 ?d)))", "(asin 1.1): math domain error"),
    ("(log (- ?d ?d))", "(log 0.0): math domain error"),
    ("(exp (* 1000.0 ?d))", "(exp 5000.0): math range error"),
    ("(* ?d 1e308 1e308)", "the result is inf, not a finite number"),
    ("(- (* 1e308 ?d 10.0) (* 1e308 ?d 10.0))", "the result is nan"),
]


@pytest.mark.parametrize(("change", "what"), FAULTS, ids=[w for _, w in FAULTS])
def test_a_fault_in_a_process_names_the_rule_bindings_and_step(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], change: str, what: str
) -> None:
    code, out, err = simulate(capsys, problem(tmp_path, change=change), "--json")
    assert code == 2 and error_only(out)
    assert "in process move :changes ^distance" in err
    assert what in err
    assert "(bindings: ?d = 5.0, ?m = 1.0, ?o = O1, ?r = R1)" in err or (
        "(bindings: ?d = 5.0, ?o = O1, ?r = R1)" in err
    )
    assert "(at step 0 of simulating (go R1 O1))" in err


def test_a_fault_at_a_later_step_names_that_step(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = problem(tmp_path, function="(/ 1.0 (- ?d 4.0))")
    code, _, err = simulate(capsys, path)
    assert code == 2
    assert "in motive near :function: (/ 1.0 0.0): division by zero" in err
    assert "?d = 4.0" in err and "(at step 4 of simulating (go R1 O1))" in err
    assert "numbers.pug:18:14:" in err


def test_a_fault_during_planning_is_reported_the_same_way(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = problem(tmp_path, function="(/ 1.0 (- ?d 4.0))")
    code, out, err = run(capsys, "plan", str(path), "--json")
    assert code == 2 and error_only(out)
    assert "division by zero" in err and "at step 4 of simulating" in err


def test_a_fault_in_inference_names_the_concept_and_bindings(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = problem(tmp_path, veracity="(acos (/ ?d 2.0))")
    code, out, err = run(capsys, "infer", str(path), "--json")
    assert code == 2 and error_only(out)
    assert "in concept near :veracity: (acos 2.5): math domain error" in err
    assert "?d = 5.0" in err


def test_an_attribute_overflowing_to_infinity_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = problem(tmp_path, change="1e308", distance="1e308")
    code, out, err = simulate(capsys, path, "--json")
    assert code == 2 and error_only(out)
    assert "^distance of O1 became inf" in err and "at step 0" in err


def test_an_attribute_overflow_names_the_process(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = problem(tmp_path, change="1e308", distance="1e308")
    _, _, err = simulate(capsys, path)
    assert "process move" in err


def test_a_utility_that_overflows_is_an_error_not_an_infinity(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = problem(tmp_path, function="1e308")
    code, out, err = simulate(capsys, path, "--json", "--set", "step-limit=5")
    assert code == 2 and error_only(out)
    assert "utility" in err and "motive near" in err


def test_a_control_sum_that_overflows_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = problem(tmp_path, control="(robot ^id ?r ^push 1e308)")
    code, out, err = run(
        capsys,
        "simulate",
        str(path),
        "--intention",
        "(go R1 O1)",
        "--intention",
        "(go2 R1 O1)",
        "--set",
        "step-limit=5",
        "--json",
    )
    assert code == 2 and error_only(out)
    assert "^push" in err


def _recharge_worth(folder: Path, worth: str) -> Path:
    """The vacuum recharge scenario with a cleaned cell worth `worth`."""
    domain = DOMAINS_DIR / "vacuum"
    knowledge = (domain / "vacuum.pug").read_text(encoding="utf-8")
    (folder / "scenarios").mkdir()
    (folder / "vacuum.pug").write_text(
        knowledge.replace(":function 10.0", f":function {worth}", 1), encoding="utf-8"
    )
    scenario = folder / "scenarios" / "recharge.pug"
    scenario.write_bytes((domain / "scenarios" / "recharge.pug").read_bytes())
    return scenario


@pytest.mark.parametrize("output", [(), ("--json",), ("--trace", "t.jsonl")])
def test_a_task_plan_utility_that_overflows_is_an_error(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    output: tuple[str, ...],
) -> None:
    # Each motion plan's utility is finite (-1e308 for each cleaned cell),
    # their sum over the task plan is not.
    monkeypatch.chdir(tmp_path)
    path = _recharge_worth(tmp_path, "-1e308")
    code, out, err = run(capsys, "plan", str(path), *output)
    assert code == 2 and error_only(out)
    assert "the utility of a task plan summed to -inf over its motion plans" in err
    assert "(vacuum V1 C1) -1e+308" in err and "(vacuum V1 C2) -1e+308" in err
    if output[:1] == ("--trace",):
        last = json.loads((tmp_path / "t.jsonl").read_text().splitlines()[-1])
        assert last["event"] == "run_finished" and last["status"] == "error"


@pytest.mark.parametrize("command", ["simulate", "plot"])
def test_a_replayed_plan_whose_utility_overflows_is_an_error(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    command: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    assert main(["plan", "vacuum/recharge", "--json"]) == 0
    (tmp_path / "plan.json").write_text(capsys.readouterr().out, encoding="utf-8")
    path = _recharge_worth(tmp_path, "-1e308")
    args = [command, str(path), "--plan", "plan.json", "--json"]
    code, out, err = run(capsys, *args, *(["-o", "p.png"] if command == "plot" else []))
    assert code == 2 and error_only(out)
    assert "the utility of a task plan summed to -inf over its motion plans" in err


@pytest.mark.parametrize("output", [("--json",), ("--trace", "t.jsonl")])
def test_negative_utilities_that_overflow_are_an_error(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    output: tuple[str, ...],
) -> None:
    # -1e308, +1e308, -1e308: the running total stays finite, the negative
    # utility (summed per source in the motion planner and the trace) is not.
    monkeypatch.chdir(tmp_path)
    path = problem(
        tmp_path,
        function="(cond ((> ?d 4.9) -1e308) ((> ?d 4.6) 1e308) ((> ?d 4.4) -1e308)"
        " (t 0.0))",
    )
    code, out, err = run(capsys, "plan", str(path), *output)
    assert code == 2 and error_only(out)
    assert "the negative utility summed to -inf over 2 values of motive near" in err


def _strict(text: str) -> object:
    def refuse(constant: str) -> object:
        raise AssertionError(f"non-finite number {constant} in JSON output")

    return json.loads(text, parse_constant=refuse)


@pytest.mark.parametrize("name", ["navigation", "obstacles", "delivery", "selection"])
def test_json_outputs_and_traces_hold_only_finite_numbers(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str
) -> None:
    trace = tmp_path / f"{name}.jsonl"
    code, out, _ = run(capsys, "plan", f"rover/{name}", "--json", "--trace", str(trace))
    assert code == 0
    _strict(out)
    for line in trace.read_text().splitlines():
        _strict(line)
