"""Bounds in sweep files and results databases (issue 23, items 9 and 10).

Every number in a sweep file is checked before a cell runs (a seed SQLite
cannot store, an integer too long for Python to convert); a cell whose
result cannot be stored becomes an error cell and the sweep goes on; and a
results database that pugu did not write is refused at its row and column.
"""

from __future__ import annotations

import json
import shutil
import sqlite3
from concurrent.futures import ThreadPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest
from helpers import stored, write

from pugu.cli import main
from pugu.sweep import jobs
from pugu.sweep.runner import run_sweep
from pugu.sweep.spec import load_sweep
from pugu.sweep.store import open_store

NAV = 'scenarios = ["rover/navigation"]\n'

BAD_NUMBERS = [
    (NAV + "seeds = [0, 9223372036854775808]\n", 2, 1, "seeds must be"),
    (NAV + f"seeds = [{'9' * 5000}]\n", 2, 10, "a number of more than 4300 digits"),
    (NAV + f"[grid]\navoid-gain = [1, {'7' * 4301}]\n", 3, 18, "4300 digits"),
    (NAV + "[grid]\navoid-gain = [-9223372036854775808]\n", 3, 1, "a whole number"),
    (NAV + "[[cases]]\nstep-limit = 99999999999999999999\n", 3, 1, "a whole number"),
]


@pytest.mark.parametrize(
    ("text", "line", "col", "message"), BAD_NUMBERS, ids=[b[3] for b in BAD_NUMBERS]
)
def test_a_number_out_of_bounds_is_a_located_error(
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
    assert err.startswith(f"{path}:{line}:{col}: "), err[:300]
    assert message in err.splitlines()[0]
    assert "internal error" not in err and "Traceback" not in err
    assert not (tmp_path / "s.sqlite").exists()


def test_a_scenario_name_too_long_for_the_file_system_is_a_located_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write(tmp_path, f'scenarios = ["{"A" * 5000}"]\n')
    assert main(["sweep", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"{path}:1:14: scenario 'AAAA")
    assert "cannot be looked up: File name too long" in err and len(err) < 1000


def test_the_largest_seed_is_stored(tmp_path: Path) -> None:
    path = write(tmp_path, NAV + "seeds = [0, 9223372036854775807]\n")
    assert main(["sweep", str(path), "--workers", "1"]) == 0
    seeds = sorted(r.seed for r in stored(tmp_path / "s.sqlite").values())
    assert seeds == [0, 2**63 - 1]


def _sweep(folder: Path, db: Path) -> Any:
    sweep = load_sweep(str(write(folder, NAV + "[grid]\navoid-gain = [60, 90, 120]\n")))
    with open_store(db, create=True) as store, ThreadPoolExecutor(1) as executor:
        return run_sweep(sweep, store, executor, window=1)


def test_a_result_that_cannot_be_stored_is_an_error_cell(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    planned = jobs.JOBS["plan"]

    def huge(scenario: str, overrides: Any, seed: int) -> dict[str, Any]:
        outcome = planned(scenario, overrides, seed)
        if ("avoid-gain", "90") in overrides:
            outcome["steps"] = 2**64  # more than SQLite's INTEGER holds
        return outcome

    monkeypatch.setitem(jobs.JOBS, "plan", huge)
    outcome = _sweep(tmp_path, tmp_path / "s.sqlite")
    assert (outcome.ran, len(outcome.errors), outcome.lost) == (3, 1, ())
    error = outcome.errors[0]
    assert error.message.startswith("the result cannot be stored: steps: ")
    assert error.steps is None and error.plans is None
    rows = stored(tmp_path / "s.sqlite")
    assert sorted(r.status for r in rows.values()) == ["error", "solved", "solved"]


def test_a_cell_that_cannot_be_stored_at_all_is_left_and_the_sweep_goes_on(
    tmp_path: Path,
) -> None:
    sweep = load_sweep(str(write(tmp_path, NAV + "seeds = [0, 1]\n")))
    cells = (replace(sweep.cells[0], seed=2**63), sweep.cells[1])  # past the check
    with (
        open_store(tmp_path / "s.sqlite", create=True) as store,
        ThreadPoolExecutor(1) as executor,
    ):
        outcome = run_sweep(replace(sweep, cells=cells), store, executor, window=1)
    assert outcome.ran == 1 and len(outcome.lost) == 1
    assert "cannot be stored" in outcome.lost[0][1]
    assert [r.seed for r in stored(tmp_path / "s.sqlite").values()] == [1]


HOSTILE = [
    ("average_utility = 1e999", "column average_utility: inf, not a finite number"),
    ("average_utility = 'abc'", "column average_utility: a str value where a number"),
    ("seed = 'x'", "column seed: a str value where an integer belongs"),
    ("seed = -4", "column seed: -4, below 0"),
    ("plans = x'0102'", "column plans: a bytes value where an integer belongs"),
    ("steps = 1e300", "column steps: a float value where an integer belongs"),
    ("overrides = 'not json'", "column overrides: not the JSON pugu writes"),
    ("overrides = '[1, 2]'", "overrides that are not a JSON object of texts"),
    (f"overrides = '{{\"a\": {'9' * 5000}}}'", "found an integer of 5000 digits"),
    (f"inputs = '[{'9' * 5000}]'", "column inputs: not the JSON pugu writes"),
    ("inputs = '{}'", "inputs that are not a JSON list of {file, sha256}"),
    (f"message = '{'m' * 1_000_001}'", "a text of 1000001 characters"),
    ("status = NULL", "column status: no value"),
]


@pytest.fixture(scope="module")
def good_db(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("good")
    _sweep(folder, folder / "good.sqlite")
    return folder / "good.sqlite"


@pytest.mark.parametrize(("change", "message"), HOSTILE, ids=[h[1] for h in HOSTILE])
@pytest.mark.parametrize(
    "options", [(), ("--json",), ("--by", "avoid-gain"), ("--csv", "c.csv")]
)
def test_a_crafted_database_is_refused_at_its_row_and_column(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    good_db: Path,
    change: str,
    message: str,
    options: tuple[str, ...],
) -> None:
    db = tmp_path / "crafted.sqlite"
    shutil.copy(good_db, db)
    with sqlite3.connect(db) as connection:
        if change == "status = NULL":  # NOT NULL: rebuild the table without it
            connection.executescript(
                "CREATE TABLE copy AS SELECT * FROM cells; DROP TABLE cells;"
                "ALTER TABLE copy RENAME TO cells;"
            )
        connection.execute(f"UPDATE cells SET {change} WHERE rowid = 2")
    connection.close()
    options = tuple(str(tmp_path / o) if o == "c.csv" else o for o in options)
    assert main(["sweep", "report", str(db), *options]) == 2
    out, err = capsys.readouterr()
    assert not (tmp_path / "c.csv").exists()
    if "--json" in options:  # no report: the error as one object (issue 24)
        assert json.loads(out)["error"]["message"] in err
    else:
        assert out == ""
    assert err.startswith(f"error: {db}: row 2, "), err[:300]
    assert message in err and "internal error" not in err


def test_a_database_whose_schema_is_not_utf8_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], good_db: Path
) -> None:
    data = good_db.read_bytes()
    where = data.index(b"tablecellscells")  # the table's entry in sqlite_master
    db = tmp_path / "crafted.sqlite"
    db.write_bytes(data[:where] + b"tablece\xff\xfescells" + data[where + 15 :])
    for args in (
        ["sweep", "report", str(db)],
        ["sweep", str(write(tmp_path, NAV)), "--db", str(db)],
    ):
        assert main(args) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"error: {db}: not a pugu sweep database (a name")
        assert "internal error" not in err
