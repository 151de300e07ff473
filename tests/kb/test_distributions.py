"""Distributions in the language (issue 20): where they may stand, and errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import drifting_scenario

from pugu.cli import main


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    capsys.readouterr()
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out + captured.err


def test_a_misplaced_distribution_names_file_line_and_column(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = drifting_scenario(tmp_path, "0.0")
    text = path.read_text().replace(
        "(processes",
        "(concepts ((odd ^id ?o) :elements ((object ^id ?o))\n"
        "   :veracity (uniform 0.0 1.0)))\n(processes",
    )
    path.write_text(text)
    code, out = _run(capsys, "check", str(path))
    assert code == 1, out
    assert "drifting.pug:2:14: error[E123]: distribution (uniform ...)" in out
    assert "as the whole value of a skill's :control or a process's :changes" in out
    code, out = _run(capsys, "plan", str(path))
    assert code == 2
    assert "drifting.pug:2:14" in out
    assert "Traceback" not in out


def test_a_distribution_as_a_change_checks_and_prints_as_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = drifting_scenario(tmp_path, "(gaussian (* 0.0 ?a) 0.5)")
    code, out = _run(capsys, "check", str(path))
    assert code == 0, out
    code, out = _run(capsys, "fmt", str(path))
    assert code == 0
    assert "^angle (gaussian (* 0.0 ?a) 0.5)" in out


def test_a_negative_deviation_is_a_located_error_when_unsampled(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = drifting_scenario(tmp_path, "(gaussian 0.0 (- 1.0))")
    code, out = _run(capsys, "plan", str(path))
    assert code == 2, out
    assert "drifting.pug:" in out
    assert "gaussian" in out
    assert "Traceback" not in out
