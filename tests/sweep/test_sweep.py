"""Sweeps in one process: sweep files, the store, the runner, reports, the CLI."""

from __future__ import annotations

import io
import json
import math
import multiprocessing
import re
import sqlite3
import time
from collections.abc import Callable
from concurrent.futures import BrokenExecutor, Future, ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from helpers import stored, write
from rich.console import Console

from pugu.cli import main
from pugu.domains import DOMAINS_DIR, resolve
from pugu.kb.load import load_problem
from pugu.sweep import jobs
from pugu.sweep.jobs import run_cell
from pugu.sweep.pool import LocalPool
from pugu.sweep.progress import ProgressDisplay
from pugu.sweep.runner import SweepOutcome, run_sweep
from pugu.sweep.spec import Sweep, cell_key, load_sweep
from pugu.sweep.store import CellRow, open_store

SCENARIOS = [f"rover/{n}" for n in ("navigation", "obstacles", "delivery", "selection")]


def run(
    sweep: Sweep,
    db: Path,
    executor: ThreadPoolExecutor | None = None,
    **options: Any,
) -> SweepOutcome:
    with open_store(db, create=True) as store, executor or ThreadPoolExecutor(2) as ex:
        return run_sweep(sweep, store, ex, window=4, **options)


@pytest.fixture(scope="module")
def shipped_db(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The shipped example sweep, run once in threads."""
    db = tmp_path_factory.mktemp("shipped") / "rover.sqlite"
    outcome = run(load_sweep("rover/rover"), db)
    assert outcome.ran == 24 and not outcome.errors and not outcome.lost
    return db


# The sweep file


def test_shipped_sweep_is_four_scenarios_by_two_gains_by_three_thresholds() -> None:
    sweep = load_sweep("rover/rover")
    assert sweep.name == "rover" and sweep.job == "plan"
    assert sweep.default_db == Path("rover.sqlite")  # the working folder
    assert [c.scenario for c in sweep.cells[::6]] == SCENARIOS
    assert [c.overrides for c in sweep.cells[:6]] == [
        (("avoid-gain", gain), ("satisfaction-threshold", threshold))
        for gain in ("60", "90")
        for threshold in ("0.98", "0.99", "0.995")
    ]
    assert len({c.key for c in sweep.cells}) == 24
    assert {c.seed for c in sweep.cells} == {0}


def test_shipped_sweep_thresholds_keep_every_scenario_plannable(
    shipped_db: Path,
) -> None:
    rows = stored(shipped_db).values()
    assert {r.status for r in rows} == {"solved"}
    assert all(r.plans and r.plans >= 1 for r in rows)


def test_cell_key_is_scenario_sorted_overrides_seed_and_job() -> None:
    key = cell_key("rover/navigation", (("b", "1"), ("a", "2")), 3, "plan")
    assert key == '["rover/navigation",[["a","2"],["b","1"]],3,"plan"]'
    assert key == cell_key("rover/navigation", (("a", "2"), ("b", "1")), 3, "plan")


def test_cases_combine_with_every_grid_value_and_seed(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        'scenarios = ["rover/navigation"]\nseeds = [0, 1]\n'
        "[grid]\navoid-gain = [60.0, 90]\n"
        "[[cases]]\nmax-solutions = 1\n[[cases]]\nmax-solutions = 2\n",
    )
    cells = load_sweep(str(path)).cells
    assert [(dict(c.overrides), c.seed) for c in cells[:4]] == [
        ({"avoid-gain": "60.0", "max-solutions": "1"}, 0),
        ({"avoid-gain": "60.0", "max-solutions": "1"}, 1),
        ({"avoid-gain": "90", "max-solutions": "1"}, 0),
        ({"avoid-gain": "90", "max-solutions": "1"}, 1),
    ]
    assert len(cells) == 8
    assert load_sweep(str(path)).default_db == tmp_path / "s.sqlite"


def test_a_scenario_path_is_relative_to_the_sweep_file(tmp_path: Path) -> None:
    text = resolve("rover/navigation").read_text(encoding="utf-8")
    knowledge = str(DOMAINS_DIR / "rover" / "rover.pug")
    (tmp_path / "mine").mkdir()
    scenario = tmp_path / "mine" / "nav.pug"
    scenario.write_text(text.replace('"../rover.pug"', json.dumps(knowledge)))
    cell = load_sweep(str(write(tmp_path, 'scenarios = ["mine/nav.pug"]\n'))).cells[0]
    assert cell.scenario == "mine/nav.pug" and cell.target == str(scenario)
    assert run_cell("plan", cell.target, (), 0)["steps"] == 98


def test_the_example_in_docs_sweeps_md_is_a_valid_sweep_file(tmp_path: Path) -> None:
    docs = Path(__file__).resolve().parents[2] / "docs" / "sweeps.md"
    (example,) = re.findall(
        r"```toml\n(.*?)```", docs.read_text(encoding="utf-8"), re.S
    )
    cells = load_sweep(str(write(tmp_path, example))).cells
    assert len(cells) == 2 * 2 * (2 * 3)  # scenarios, cases, grid
    assert cells[0].overrides == (
        ("avoid-gain", "60"),
        ("max-solutions", "1"),
        ("satisfaction-threshold", "0.98"),
    )


BAD_SPECS = [
    ('job = "fly"\nscenarios = ["rover/navigation"]\n', 1, 1, "unknown job 'fly'"),
    ('scenarios = ["rover/navigation"\n', 2, 1, "bad TOML"),
    ('scenarios = ["rover/navigation", "rover/nope"]\n', 1, 34, "rover/nope"),
    ('scenarios = ["rover/navigation"]\nseed = [1]\n', 2, 1, "unknown key 'seed'"),
    ("scenarios = []\n", 1, 1, "scenarios must be a non-empty list"),
    ('scenarios = ["rover/navigation"]\nseeds = [-1]\n', 2, 1, "seeds must be"),
    (
        'scenarios = ["rover/navigation"]\n\n[grid]\navoid-gian = [1]\n',
        4,
        1,
        "unknown setting 'avoid-gian' for scenario rover/navigation",
    ),
    (
        'scenarios = ["rover/navigation"]\n[grid]\nstep-limit = [true]\n',
        3,
        1,
        "expected a number or a string, found bool",
    ),
    (
        'scenarios = ["rover/navigation"]\n[grid]\n  avoid-gain = [60, 60]\n',
        3,
        3,
        "duplicate value of avoid-gain '60'",
    ),
    (
        'scenarios = ["rover/navigation"]\n[grid]\navoid-gain = [60]\n'
        "[[cases]]\nstep-limit = 9\n[[cases]]\navoid-gain = 90\n",
        7,
        1,
        "'avoid-gain' is set both in a case and in the grid",
    ),
    ('scenarios = ["rover/navigation"]\ngrid = [1]\n', 2, 1, "grid must be a table"),
]


@pytest.mark.parametrize(
    ("text", "line", "col", "message"), BAD_SPECS, ids=[b[3] for b in BAD_SPECS]
)
def test_a_bad_sweep_file_is_a_located_error(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    text: str,
    line: int,
    col: int,
    message: str,
) -> None:
    path = write(tmp_path, text)
    assert main(["sweep", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:{line}:{col}: "), err
    assert message in err.splitlines()[0]
    assert "Traceback" not in err
    assert not (tmp_path / "s.sqlite").exists()


def test_a_missing_sweep_file_names_the_shipped_ones(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["sweep", "no/such.toml"]) == 2
    assert "expected a path or one of rover/evaluate, rover/rover" in (
        capsys.readouterr().err
    )


# Running


def test_a_cell_that_raises_is_recorded_and_the_sweep_goes_on(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        'scenarios = ["rover/navigation"]\n'
        "[[cases]]\nsatisfaction-threshold = 0.99\n"
        "[[cases]]\nsatisfaction-threshold = 1.5\n",
    )
    outcome = run(load_sweep(str(path)), tmp_path / "s.sqlite")
    assert (outcome.ran, len(outcome.errors), outcome.lost) == (2, 1, ())
    error = outcome.errors[0]
    assert error.status == "error" and error.plans is None
    assert error.message == (
        "setting satisfaction-threshold = 1.5 is out of range: expected 0 to 1"
    )
    good = next(r for r in stored(tmp_path / "s.sqlite").values() if r is not error)
    assert good.status == "solved" and good.message is None
    assert (good.plans, good.steps) == (1, 98)
    assert good.average_utility == pytest.approx(10 / 98)
    assert good.success is None and good.collisions is None
    files = load_problem(resolve("rover/navigation")).files
    expected = [{"file": f.path.name, "sha256": f.sha256} for f in files]
    assert json.loads(good.inputs) == expected == json.loads(error.inputs)
    assert good.pugu_version == "0.1.0"


def test_an_unexpected_exception_in_a_job_is_an_error_cell(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def broken(scenario: str, overrides: Any, seed: int) -> dict[str, Any]:
        return {"status": str(1 / 0)}

    monkeypatch.setitem(jobs.JOBS, "plan", broken)
    outcome = run_cell("plan", "rover/navigation", (), 0)
    assert outcome["status"] == "error"
    assert outcome["message"].startswith("internal error: ZeroDivisionError")
    assert outcome["seconds"] >= 0 and outcome["pugu_version"] == "0.1.0"


def test_a_rerun_skips_finished_cells(tmp_path: Path) -> None:
    path = write(tmp_path, 'scenarios = ["rover/navigation", "rover/delivery"]\n')
    db = tmp_path / "s.sqlite"
    first = run(load_sweep(str(path)), db)
    before = stored(db)
    again = run(load_sweep(str(path)), db)
    assert (first.ran, first.skipped, again.ran, again.skipped) == (2, 0, 0, 2)
    assert stored(db) == before


def test_retry_errors_runs_only_the_error_cells_again(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        'scenarios = ["rover/navigation"]\n[grid]\nstep-limit = [500, 0]\n',
    )
    db = tmp_path / "s.sqlite"
    run(load_sweep(str(path)), db)
    before = stored(db)
    outcome = run(load_sweep(str(path)), db, retry_errors=True)
    after = stored(db)
    assert (outcome.ran, outcome.skipped, len(outcome.errors)) == (1, 1, 1)
    (ok,) = [k for k, r in before.items() if r.status != "error"]
    (bad,) = [k for k, r in before.items() if r.status == "error"]
    assert after[ok] == before[ok]
    assert after[bad].finished_at > before[bad].finished_at


class _FailingExecutor(ThreadPoolExecutor):
    """Fails obstacles cells as a dead worker would; breaks after `limit` submits."""

    def __init__(self, limit: int = 1000) -> None:
        super().__init__(2)
        self.limit = limit

    def submit(
        self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any
    ) -> Future[Any]:
        self.limit -= 1
        if self.limit < 0:
            raise BrokenExecutor("the pool is gone")
        if "obstacles" in args[1]:
            failed: Future[Any] = Future()
            failed.set_exception(OSError("worker died"))
            return failed
        return super().submit(fn, *args, **kwargs)


def test_cells_the_executor_loses_are_not_recorded_and_run_next_time(
    tmp_path: Path,
) -> None:
    path = write(tmp_path, 'scenarios = ["rover/navigation", "rover/obstacles"]\n')
    db = tmp_path / "s.sqlite"
    outcome = run(load_sweep(str(path)), db, _FailingExecutor())
    assert outcome.ran == 1 and outcome.errors == ()
    assert [(c.scenario, why) for c, why in outcome.lost] == [
        ("rover/obstacles", "OSError: worker died")
    ]
    assert [r.scenario for r in stored(db).values()] == ["rover/navigation"]
    again = run(load_sweep(str(path)), db)
    assert (again.ran, again.skipped, again.lost) == (1, 1, ())


def test_a_broken_executor_leaves_the_rest_for_the_next_run(tmp_path: Path) -> None:
    path = write(tmp_path, 'scenarios = ["rover/navigation", "rover/delivery"]\n')
    outcome = run(load_sweep(str(path)), tmp_path / "s.sqlite", _FailingExecutor(1))
    assert outcome.ran == 1
    assert [(c.scenario, why) for c, why in outcome.lost] == [
        ("rover/delivery", "BrokenExecutor: the pool is gone")
    ]


def test_stopping_the_local_pool_ends_its_workers_and_no_other_process() -> None:
    other = multiprocessing.get_context("spawn").Process(target=time.sleep, args=(60,))
    other.start()
    try:
        pool = LocalPool(1)
        running = pool.submit(time.sleep, 60)
        while not running.running() or len(multiprocessing.active_children()) < 2:
            time.sleep(0.01)  # until the worker process exists
        started = time.monotonic()
        pool.stop()
        with pytest.raises(BrokenExecutor):
            running.result(timeout=30)
        assert time.monotonic() - started < 10
        assert other.is_alive()
    finally:
        other.kill()
        other.join()


def test_the_command_runs_on_a_process_pool_and_exits_1_on_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(
        tmp_path, 'scenarios = ["rover/navigation"]\n[grid]\nstep-limit = [500, 0]\n'
    )
    assert main(["sweep", str(path), "--workers", "1"]) == 1
    out = capsys.readouterr().out
    assert out.startswith("s: 2 cells: 2 ran in ")
    assert "1 errors; 0 not run" in out
    assert "error: rover/navigation plan step-limit=0 seed=0: setting step-limit" in out
    assert main(["sweep", "run", str(path), "--json"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert (data["cells"], data["ran"], data["skipped"]) == (2, 0, 2)
    assert [e["status"] for e in data["errors"]] == ["error"]
    assert data["db"] == str(tmp_path / "s.sqlite")


def test_workers_and_cluster_together_are_a_usage_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["sweep", "rover/rover", "--workers", "2", "--cluster", "tcp://x:8786"]
    assert main(args) == 2
    assert "give --workers or --cluster, not both" in capsys.readouterr().err


# The store


def test_report_refuses_a_file_that_is_not_a_results_database(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    text = write(tmp_path, "scenarios = []\n")
    other = tmp_path / "other.sqlite"
    with sqlite3.connect(other) as connection:
        connection.execute("CREATE TABLE things (x)")
    for path in (text, other, tmp_path / "missing.sqlite"):
        assert main(["sweep", "report", str(path)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"error: {path}: ") and "Traceback" not in err
    assert main(["sweep", "rover/rover", "--db", str(other)]) == 2
    assert "not a pugu sweep database" in capsys.readouterr().err


# Reports


def test_report_lists_every_cell(
    shipped_db: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["sweep", "report", str(shipped_db)]) == 0
    out = capsys.readouterr().out
    assert "24 cells" in out and "satisfaction-threshold" in out
    assert "success" not in out  # plan jobs measure no success
    assert main(["sweep", "report", str(shipped_db), "--json"]) == 0
    cells = json.loads(capsys.readouterr().out)["cells"]
    assert len(cells) == 24
    assert cells[0]["overrides"] == {
        "avoid-gain": "60",
        "satisfaction-threshold": "0.98",
    }
    assert cells[0]["scenario"] == "rover/delivery"  # scenario order, then values


def test_report_groups_by_a_parameter(
    shipped_db: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    rows = list(stored(shipped_db).values())
    assert (
        main(["sweep", "report", str(shipped_db), "--by", "avoid-gain", "--json"]) == 0
    )
    groups = json.loads(capsys.readouterr().out)["groups"]
    assert [g["values"] for g in groups] == [{"avoid-gain": "60"}, {"avoid-gain": "90"}]
    for group in groups:
        members = [
            r
            for r in rows
            if r.parameters["avoid-gain"] == group["values"]["avoid-gain"]
        ]
        expected = math.fsum(r.average_utility or 0.0 for r in members) / 12
        assert (group["cells"], group["errors"]) == (12, 0)
        assert group["means"]["average_utility"] == expected
        assert group["means"]["success"] is None
    obstacles_60 = [
        r
        for r in rows
        if r.scenario == "rover/obstacles" and r.parameters["avoid-gain"] == "60"
    ]
    assert all((r.average_utility or 0) < 0 for r in obstacles_60)  # collisions
    assert main(["sweep", "report", str(shipped_db), "--by", "scenario"]) == 0
    assert "mean average utility" in capsys.readouterr().out


def test_report_writes_csv_and_a_plot_atomically(
    shipped_db: Path, tmp_path: Path
) -> None:
    csv_path, png = tmp_path / "cells.csv", tmp_path / "plot.png"
    args = ["sweep", "report", str(shipped_db), "--by", "avoid-gain", "--x"]
    args += ["satisfaction-threshold", "--csv", str(csv_path), "--plot", str(png)]
    assert main(args) == 0
    lines = csv_path.read_text(encoding="utf-8").splitlines()
    assert len(lines) == 25
    assert lines[0].startswith(
        "key,scenario,job,seed,avoid-gain,satisfaction-threshold,status,message,"
    )
    assert png.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cells.csv", "plot.png"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--by", "nope"], "unknown name 'nope' in the results: expected one of"),
        (["--plot", "x.png", "--x", "nope"], "unknown name 'nope'"),
        (["--plot", "x.png", "--metric", "success"], "nothing to plot"),
    ],
)
def test_report_errors(
    shipped_db: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    args: list[str],
    message: str,
) -> None:
    args = [str(tmp_path / a) if a.endswith(".png") else a for a in args]
    assert main(["sweep", "report", str(shipped_db), *args]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "x.png").exists()


# Progress


def test_progress_display_shows_done_failed_and_already_finished() -> None:
    stream = io.StringIO()
    console = Console(file=stream, force_terminal=True, width=150)
    sweep = load_sweep("rover/rover")
    row = CellRow(
        key="k",
        scenario="s",
        job="plan",
        seed=0,
        overrides="{}",
        status="error",
        message="m",
        plans=None,
        average_utility=None,
        steps=None,
        success=None,
        collisions=None,
        seconds=0.0,
        finished_at="t",
        pugu_version="0.1.0",
        inputs="[]",
    )
    with ProgressDisplay(console, "rover") as display:
        display.started(3, 21)
        display.finished(row)
        display.finished(replace(row, status="solved"))
        display.lost(sweep.cells[0], OSError("gone"))
    text = stream.getvalue()
    assert "rover (21 already finished)" in text
    assert "3/3" in text and "2 failed" in text and "cells/s" in text
