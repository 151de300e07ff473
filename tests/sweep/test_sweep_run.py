"""Sweeps of executions: the ``run`` job and the shipped evaluation sweep."""

from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest
from helpers import stored, write

from pugu.cli import main
from pugu.domains import resolve
from pugu.errors import PugError
from pugu.execution.worlds import run_in_world
from pugu.kb.load import load_problem
from pugu.sweep.jobs import run_cell
from pugu.sweep.runner import run_sweep
from pugu.sweep.spec import load_sweep
from pugu.sweep.store import open_store
from pugu.world.noise import parse_noise

SMALL = """
name = "small"
job = "run"
scenarios = ["rover/navigation", "rover/obstacles"]
seeds = [0, 1]
[grid]
noise = [0, 1]
avoid-margin = [0.2]
"""


def test_the_shipped_evaluation_sweep_runs_every_scenario_with_and_without_noise() -> (
    None
):
    sweep = load_sweep("rover/evaluate")
    assert sweep.job == "run" and len(sweep.cells) == 80
    assert len({c.key for c in sweep.cells}) == 80
    assert {dict(c.overrides)["noise"] for c in sweep.cells} == {"0", "1"}
    assert {c.seed for c in sweep.cells} == set(range(10))


def test_a_run_cell_is_one_seeded_execution() -> None:
    overrides = (("avoid-margin", "0.2"), ("noise", "1"), ("world", "builtin"))
    outcome = run_cell("run", "rover/obstacles", overrides, 3)
    problem = load_problem(resolve("rover/obstacles"), [("avoid-margin", "0.2")])
    expected = run_in_world(problem, "builtin", noise=parse_noise("1"), seed=3)
    assert outcome["status"] == ("success" if expected.success else "failure")
    assert outcome["success"] == (1.0 if expected.success else 0.0)
    assert outcome["collisions"] == expected.collisions
    assert outcome["steps"] == expected.cycles
    assert outcome["plans"] == 1 + expected.replans
    assert outcome["average_utility"] is None


def test_a_sweep_of_runs_records_success_and_collisions(tmp_path: Path) -> None:
    sweep = load_sweep(str(write(tmp_path, SMALL)))
    db = tmp_path / "small.sqlite"
    with open_store(db, create=True) as store, ThreadPoolExecutor(2) as pool:
        outcome = run_sweep(sweep, store, pool, window=4)
    assert outcome.ran == 8 and not outcome.errors
    rows = list(stored(db).values())
    assert {r.status for r in rows} == {"success"}
    assert {r.success for r in rows} == {1.0} and {r.collisions for r in rows} == {0}
    quiet = {
        (r.scenario, r.seed): r.steps for r in rows if r.parameters["noise"] == "0"
    }
    for scenario in ("rover/navigation", "rover/obstacles"):  # no noise: seeds alike
        assert quiet[(scenario, 0)] == quiet[(scenario, 1)]


def test_a_report_gives_the_success_rate_by_noise(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(tmp_path, SMALL)
    db = tmp_path / "small.sqlite"
    assert main(["sweep", str(path), "--db", str(db), "--workers", "1"]) == 0
    capsys.readouterr()
    assert main(["sweep", "report", str(db), "--by", "noise", "--json"]) == 0
    groups = json.loads(capsys.readouterr().out)["groups"]
    assert [g["values"] for g in groups] == [{"noise": "0"}, {"noise": "1"}]
    assert all(g["means"]["success"] == 1.0 and g["cells"] == 4 for g in groups)
    png = tmp_path / "success.png"  # the default metric: what run cells measure
    assert main(["sweep", "report", str(db), "--x", "noise", "--plot", str(png)]) == 0
    assert png.read_bytes().startswith(b"\x89PNG")


def test_world_and_noise_are_not_settings_of_a_plan_sweep(tmp_path: Path) -> None:
    text = SMALL.replace('job = "run"', 'job = "plan"')
    with pytest.raises(PugError, match="unknown setting 'noise'"):
        load_sweep(str(write(tmp_path, text)))


def test_an_unknown_world_is_that_cell_s_error() -> None:
    outcome = run_cell("run", "rover/navigation", (("world", "mars"),), 0)
    assert outcome["status"] == "error"
    assert "unknown world 'mars'" in outcome["message"]
