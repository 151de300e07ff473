"""``pugu run`` and ``pugu evaluate``: exit codes, --json fields, traces."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from pugu.cli import main


def run_json(
    args: list[str], capsys: pytest.CaptureFixture[str]
) -> tuple[int, dict[str, Any]]:
    code = main(args)
    return code, json.loads(capsys.readouterr().out)


def test_run_json_reports_success_collisions_cycles_and_replans(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, body = run_json(["run", "rover/obstacles", "--json"], capsys)
    assert code == 0
    assert body["success"] is True
    assert body["collisions"] == 0
    assert body["replans"] == 0
    assert body["cycles"] > 50
    assert body["world"] == "builtin"


def test_run_with_noise_surprise_and_a_trace(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = tmp_path / "run.jsonl"
    args = ["run", "rover/obstacles", "--noise", "1", "--seed", "3"]
    args += ["--set", "avoid-margin=0.2", "--surprise", "move:O2:4.5,0.3@20"]
    code = main([*args, "--trace", str(trace)])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "success" in out
    kinds = {json.loads(line)["event"] for line in trace.read_text().splitlines()}
    assert {"run_started", "executed", "run_finished"} <= kinds


def test_a_run_that_cannot_finish_in_time_exits_1(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, body = run_json(
        ["run", "rover/navigation", "--cycle-limit", "5", "--json"], capsys
    )
    assert code == 1
    assert body["success"] is False
    assert body["cycles"] == 5


@pytest.mark.parametrize(
    "bad", [["--noise", "speed=1"], ["--surprise", "add:O9@3"], ["--world", "mars"]]
)
def test_bad_run_options_exit_2(bad: list[str]) -> None:
    assert main(["run", "rover/navigation", *bad]) == 2


def test_evaluate_json_gives_one_result_per_scenario(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["evaluate", "rover/navigation", "rover/delivery", "--runs", "2"]
    code, body = run_json([*args, "--noise", "1", "--json"], capsys)
    assert code == 0
    results = body["results"]
    assert [r["scenario"] for r in results] == ["navigation", "delivery"]
    for result in results:
        assert result["runs"] == 2
        assert result["success_rate"] == 1.0
        assert result["collisions"] == 0
        assert result["mean_cycles"] > 0
        assert result["mean_replans"] >= 0


def test_evaluate_prints_a_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["evaluate", "rover/navigation", "--runs", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[:3] == ["scenario", "runs", "success"]
    assert lines[1].split()[:3] == ["navigation", "1", "100%"]


def test_run_draws_the_executed_path_beside_the_planned_one(tmp_path: Path) -> None:
    png = tmp_path / "run.png"
    assert main(["run", "rover/navigation", "-o", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"
    assert main(["run", "rover/navigation", "--animate", str(tmp_path / "a.png")]) == 2


@pytest.mark.slow
def test_run_animates_the_execution(tmp_path: Path) -> None:
    gif = tmp_path / "run.gif"
    assert main(["run", "rover/navigation", "--animate", str(gif)]) == 0
    assert gif.read_bytes()[:3] == b"GIF"
