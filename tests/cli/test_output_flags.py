"""One name for output files, and one message for each file written (issue 24).

``-o/--output`` names the main output of every command that writes one;
the spellings each command had before (``--out`` on ``demo``, ``--export``
on ``view``, ``--db`` on ``sweep run``, ``-o`` alone on ``run``) stay, as
public interfaces. Every file written is named on stderr, ``wrote PATH
(KIND)``, with a word when an earlier file of that name was replaced.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from helpers import expected_text, write

from pugu.cli import main

SWEEP = 'scenarios = ["rover/navigation"]\n'


@pytest.fixture
def here(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """An empty current folder, so that messages name short relative paths."""
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _err(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    capsys.readouterr()
    assert main(list(args)) == 0
    return capsys.readouterr().err


def _quick_drawing(item: Any, out: Path) -> list[dict[str, Any]]:
    """What `pugu.cli.demo._draw` returns, with only the table written."""
    path = out / f"{item.name}.txt"
    path.write_text(item.tables, encoding="utf-8")
    return [{"path": str(path), "kind": "table"}]


@pytest.mark.parametrize("flag", ["-o", "--output", "--out"])
def test_demo_writes_into_the_folder_named_by_o_output_or_out(
    flag: str,
    here: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr("pugu.cli.demo._draw", _quick_drawing)
    err = _err(capsys, "demo", flag, "pictures")
    names = ["navigation", "obstacles", "delivery", "selection"]
    assert err == "".join(f"wrote pictures/{n}.txt (table)\n" for n in names)
    assert sorted(p.name for p in (here / "pictures").iterdir()) == sorted(
        f"{n}.txt" for n in names
    )
    again = _err(capsys, "demo", flag, "pictures")
    assert "wrote pictures/navigation.txt (table; replaced an earlier " in again


def test_demo_json_names_its_folder_out_as_before(
    here: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr("pugu.cli.demo._draw", _quick_drawing)
    capsys.readouterr()
    assert main(["demo", "-o", "d", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["out"] == "d"


@pytest.mark.parametrize("flag", ["-o", "--output"])
def test_run_writes_its_picture_with_o_or_output(
    flag: str, here: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    err = _err(capsys, "run", "rover/navigation", flag, "run.png")
    assert err == "wrote run.png (picture)\n"
    assert (here / "run.png").read_bytes().startswith(b"\x89PNG")


@pytest.mark.parametrize("flag", ["-o", "--output", "--db"])
def test_sweep_writes_its_results_with_o_output_or_db(
    flag: str, here: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = write(here, SWEEP)
    err = _err(capsys, "sweep", str(spec), "--workers", "1", flag, "r.sqlite")
    assert err == "wrote r.sqlite (results)\n"
    assert (here / "r.sqlite").is_file() and not (here / "s.sqlite").exists()
    again = _err(capsys, "sweep", str(spec), "--workers", "1", flag, "r.sqlite")
    assert again == "wrote r.sqlite (results, added to it)\n"  # resumed, not replaced


def test_every_file_written_is_named_on_stderr(
    here: Path, capsys: pytest.CaptureFixture[str], update_golden: bool
) -> None:
    # A trace, the picture plotted from it (twice: the second replaces the
    # first), a sweep's results and its exports, and generated code.
    said = _err(capsys, "plan", "rover/obstacles", "--trace", "run.jsonl")
    said += _err(capsys, "plot", "run.jsonl")
    said += _err(capsys, "plot", "run.jsonl", "--output", "run.png", "--series")
    said += _err(capsys, "plot", "run.jsonl", "-o", "run.png")
    write(here, SWEEP)
    said += _err(capsys, "sweep", "s.toml", "--workers", "1")
    said += _err(capsys, "sweep", "report", "s.sqlite", "--csv", "s.csv")
    said += _err(capsys, "check", "rover/navigation", "--emit", "emitted")
    assert said == expected_text(__file__, "wrote", said, update_golden)
    assert "wrote run.png (trajectory; replaced an earlier run.png)\n" in said
    assert (here / "obstacles.png").is_file() and (here / "s.csv").is_file()


def test_plot_says_it_replaced_the_picture_of_an_earlier_trace(
    here: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Two traces of one scenario draw to one default name: the second says so.
    _err(capsys, "plan", "rover/navigation", "--trace", "first.jsonl")
    _err(capsys, "plan", "rover/navigation", "--trace", "second.jsonl")
    assert _err(capsys, "plot", "first.jsonl") == (
        "wrote navigation.png (trajectory)\n"
    )
    assert _err(capsys, "plot", "second.jsonl") == (
        "wrote navigation.png (trajectory; replaced an earlier navigation.png)\n"
    )


def test_plot_json_keeps_stdout_to_the_object(
    here: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    capsys.readouterr()
    assert main(["plot", "rover/navigation", "-o", "n.svg", "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["files"] == [{"path": "n.svg", "kind": "trajectory"}]
    assert err == "wrote n.svg (trajectory)\n"
