"""A sweep killed mid-way resumes: no finished cell lost or recomputed.

A subprocess runs ``python -m pugu sweep rover/rover`` on one worker; once
some cells are committed it is killed with SIGKILL (no chance to clean up).
Running the sweep again must keep every committed row as it was (same
finish time) and compute only the rest, and the result must equal an
uninterrupted run's.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from pugu.cli import main
from pugu.sweep.store import CellRow, open_store

CELLS = 24
DEADLINE = 60.0  # seconds for the subprocess to commit the first cells


def committed(db: Path) -> int:
    """Rows committed so far (0 while the database does not exist yet)."""
    try:
        uri = f"{db.as_uri()}?mode=ro"
        with sqlite3.connect(uri, uri=True, timeout=5.0) as connection:
            count: int = connection.execute("SELECT count(*) FROM cells").fetchone()[0]
    except sqlite3.Error:
        return 0
    return count


def start_sweep(db: Path) -> subprocess.Popen[str]:
    command = [sys.executable, "-m", "pugu", "sweep", "rover/rover"]
    return subprocess.Popen(
        [*command, "--workers", "1", "--db", str(db)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # its own process group, with its workers
        cwd=db.parent,
    )


def stop_when_committed(process: subprocess.Popen[str], db: Path, sig: int) -> str:
    """Send `sig` once at least 3 cells are committed; the process's stderr."""
    try:
        started = time.monotonic()
        while committed(db) < 3:
            assert process.poll() is None, process.communicate()[1]
            assert time.monotonic() - started < DEADLINE, "no cell committed"
            time.sleep(0.01)
        if sig == signal.SIGKILL:
            os.kill(process.pid, sig)  # the sweep alone, as the OOM killer would
        else:
            os.killpg(process.pid, sig)  # Ctrl-C reaches the whole group
        # stderr ends when every process holding it, the workers too, has exited
        return process.communicate(timeout=30)[1]
    finally:
        if process.poll() is None:
            process.kill()
        with contextlib.suppress(ProcessLookupError):  # workers, if any are left
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()


def rows(db: Path) -> dict[str, CellRow]:
    with open_store(db, create=False) as store:
        return {row.key: row for row in store.rows()}


def untimed_report(db: Path, capsys: pytest.CaptureFixture[str]) -> Any:
    args = ["sweep", "report", str(db), "--by", "scenario", "--by", "avoid-gain"]
    assert main([*args, "--json"]) == 0
    groups = json.loads(capsys.readouterr().out)["groups"]
    for group in groups:
        del group["means"]["seconds"]
    return groups


def test_a_killed_sweep_resumes_without_losing_or_recomputing_cells(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    db = tmp_path / "killed.sqlite"
    stop_when_committed(start_sweep(db), db, signal.SIGKILL)
    before = rows(db)
    assert 3 <= len(before) < CELLS, "the sweep was not killed mid-way"

    assert main(["sweep", "rover/rover", "--workers", "2", "--db", str(db)]) == 0
    out = capsys.readouterr().out
    assert f"{CELLS - len(before)} ran in" in out
    assert f"{len(before)} already finished; 0 errors; 0 not run" in out
    after = rows(db)
    assert len(after) == CELLS
    for key, row in before.items():
        assert after[key] == row  # same finish time: not recomputed

    fresh = tmp_path / "fresh.sqlite"
    assert main(["sweep", "rover/rover", "--workers", "2", "--db", str(fresh)]) == 0
    capsys.readouterr()
    assert [r.untimed() for r in rows(fresh).values()] == [
        r.untimed() for r in after.values()
    ]
    assert untimed_report(db, capsys) == untimed_report(fresh, capsys)


def test_an_interrupted_sweep_exits_130_and_keeps_its_cells(tmp_path: Path) -> None:
    db = tmp_path / "interrupted.sqlite"
    process = start_sweep(db)
    err = stop_when_committed(process, db, signal.SIGINT)
    assert process.returncode == 130
    assert "interrupted" in err.strip().splitlines()[-1]
    assert "Traceback" not in err
    assert 3 <= len(rows(db)) < CELLS
