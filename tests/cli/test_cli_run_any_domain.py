"""``pugu run`` and ``pugu evaluate`` on any domain: --world, --world-file,
violations and clean in --json, and surprises checked (issue 18)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from helpers import drain_world

from pugu.cli import main


def run_json(
    args: list[str], capsys: pytest.CaptureFixture[str]
) -> tuple[int, dict[str, Any]]:
    code = main(args)
    return code, json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("name", ["vacuum/recharge", "vacuum/doorway"])
def test_vacuum_runs_in_the_knowledge_world_by_default(
    name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code, body = run_json(["run", name, "--json"], capsys)
    assert code == 0
    assert body["world"] == "knowledge"
    assert body["success"] is True and body["clean"] is True
    assert body["violations"] == 0 and body["replans"] == 0


def test_the_rover_json_is_the_builtin_world_with_the_new_fields(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, body = run_json(["run", "rover/navigation", "--json"], capsys)
    assert code == 0
    assert body["world"] == "builtin"
    assert (body["violations"], body["clean"], body["cycles"]) == (0, True, 96)


def test_evaluate_json_gains_violations_and_clean(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["evaluate", "vacuum/doorway", "--runs", "3", "--noise", "1", "--json"]
    code, body = run_json(args, capsys)
    assert code == 0
    assert body["world"] == "knowledge"
    [result] = body["results"]
    assert result["violations"] == 0 and result["clean"] == 1.0
    assert result["success_rate"] == 1.0


def test_a_world_file_is_given_by_a_flag(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = drain_world(tmp_path)
    trace = tmp_path / "run.jsonl"
    args = ["run", "vacuum/doorway", "--world-file", str(world), "--json"]
    code, body = run_json([*args, "--trace", str(trace)], capsys)
    assert code == 0 and body["replans"] >= 1
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    reasons = [e["reason"] for e in events if e["event"] == "divergence"]
    assert reasons[0] == "^battery"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["run", "vacuum/recharge", "--world", "builtin"],
            "builtin world cannot run scenario recharge",
        ),
        (
            ["evaluate", "vacuum/recharge", "--world", "irsim"],
            "--world knowledge (or auto)",
        ),
        (
            ["run", "rover/obstacles", "--surprise", "move:O9:1,1@5"],
            "names O9, which is not in scenario obstacles",
        ),
        (
            ["run", "rover/obstacles", "--surprise", "set:O2:radus=1@5"],
            "did you mean ^radius?",
        ),
        (
            ["run", "vacuum/recharge", "--surprise", "add:O9:1,1,1@5"],
            "does not make new entities",
        ),
        (
            ["run", "vacuum/recharge", "--surprise", "set:C1:dirt@5"],
            "set takes ATTR=VALUE",
        ),
        (
            ["run", "vacuum/recharge", "--world-file", "nowhere.pug"],
            "nowhere.pug",
        ),
    ],
)
def test_what_cannot_run_is_a_clear_error(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(args) == 2
    err = capsys.readouterr().err
    assert message in err
    assert "Traceback" not in err


def test_a_world_file_needs_the_knowledge_world(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["run", "vacuum/doorway", "--world", "builtin"]
    assert main([*args, "--world-file", str(drain_world(tmp_path))]) == 2
    assert "expected --world knowledge or auto" in capsys.readouterr().err


def test_a_world_file_with_percepts_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    world = tmp_path / "w.pug"
    world.write_text("(scenario w :percepts ((robot ^id V1 ^x 0.0)))\n")
    assert main(["run", "vacuum/doorway", "--world-file", str(world)]) == 2
    assert "gives :percepts" in capsys.readouterr().err


def test_a_failed_run_says_why(capsys: pytest.CaptureFixture[str]) -> None:
    """The issue's complaint: a failure line with no reason. The text gains a
    `why:` line on standard error (standard output is as before) and the JSON
    an `ending`."""
    capsys.readouterr()
    assert main(["run", "vacuum/recharge", "--cycle-limit", "20"]) == 1
    out, err = capsys.readouterr()
    assert out == "recharge: failure in 20 cycles, 0 collisions, 0 replans\n"
    assert err == "why: the goals did not hold within --cycle-limit 20\n"
    assert main(["run", "vacuum/recharge", "--cycle-limit", "20", "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert report["ending"] == "cycle-limit" and report["success"] is False
    assert main(["run", "vacuum/recharge", "--json"]) == 0
    assert "ending" not in json.loads(capsys.readouterr().out)


def test_a_failed_run_names_its_last_divergence(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The battery drains 30% faster than recharge's knowledge says: the agent
    replans again and again and never gets there (docs/execution.md)."""
    world = drain_world(tmp_path, 1.3)
    capsys.readouterr()
    args = ["run", "vacuum/recharge", "--world-file", str(world), "--cycle-limit"]
    assert main([*args, "300"]) == 1
    _, err = capsys.readouterr()
    assert err.startswith("why: the goals did not hold within --cycle-limit 300 ")
    assert "(last divergence at cycle " in err and " of V1)" in err, err


def test_the_run_picture_of_a_knowledge_world_run_is_refused_before_running(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The run picture draws the rover's planar world; a drone's run there
    would put the robot at the origin and draw no path (found in review)."""
    picture = tmp_path / "run.png"
    capsys.readouterr()
    assert main(["run", "drone/deliver", "-o", str(picture)]) == 2
    out, err = capsys.readouterr()
    assert out == "" and not picture.exists()
    assert "runs in the knowledge world: draw its plan with pugu plot" in err


def test_each_evaluation_says_its_world(capsys: pytest.CaptureFixture[str]) -> None:
    """`--world auto` over a knowledge-world and a rover scenario: the top
    `world` stays `auto`, and each result names the world it ran in."""
    args = ["evaluate", "vacuum/doorway", "rover/navigation", "--runs", "1", "--json"]
    code, body = run_json(args, capsys)
    assert code == 0 and body["world"] == "auto"
    assert [(r["scenario"], r["world"]) for r in body["results"]] == [
        ("doorway", "knowledge"),
        ("navigation", "builtin"),
    ]
