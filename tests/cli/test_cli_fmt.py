"""``pugu fmt``: printing, --check and --write."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from pugu.cli import main
from pugu.cli.options import SCHEMA_VERSION
from pugu.domains import shipped_files
from pugu.lang.printer import format_file
from pugu.lang.reader import read_text

MESSY = """\
; A scenario.
(scenario s :knowledge ("k.pug")   ; the knowledge
   :goals ((robot-at ^id (R1 O1))))
"""

CANONICAL = """\
; A scenario.
(scenario s
  :knowledge ("k.pug")  ; the knowledge
  :goals ((robot-at ^id (R1 O1))))
"""


@pytest.fixture
def messy(tmp_path: Path) -> Path:
    path = tmp_path / "messy.pug"
    path.write_text(MESSY, encoding="utf-8")
    return path


@pytest.mark.parametrize("path", shipped_files(), ids=lambda p: p.stem)
def test_check_passes_on_every_shipped_file(
    path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["fmt", "--check", str(path)]) == 0
    assert capsys.readouterr().err == "1 file in canonical form\n"


def test_check_says_how_many_files_are_canonical_when_all_are(
    capsys: pytest.CaptureFixture[str],
) -> None:
    names = ["rover/rover", "rover/obstacles", "vacuum/recharge"]
    assert main(["fmt", "--check", *names]) == 0
    out, err = capsys.readouterr()
    assert (out, err) == ("", "3 files in canonical form\n")


def test_fmt_prints_the_canonical_text_of_a_shipped_name(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["fmt", "rover/navigation"]) == 0
    [path] = [p for p in shipped_files() if p.stem == "navigation"]
    assert capsys.readouterr().out == path.read_text(encoding="utf-8")


def test_fmt_prints_a_messy_file_canonically_without_touching_it(
    messy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["fmt", str(messy)]) == 0
    assert capsys.readouterr().out == CANONICAL
    assert messy.read_text(encoding="utf-8") == MESSY


def test_check_fails_on_a_messy_file_and_names_it(
    messy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["fmt", "--check", str(messy)]) == 1
    err = capsys.readouterr().err
    assert str(messy) in err
    assert err.count("\n") == 1
    assert messy.read_text(encoding="utf-8") == MESSY


def test_check_sees_carriage_returns(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "crlf.pug"
    path.write_bytes(CANONICAL.replace("\n", "\r\n").encode("utf-8"))
    assert main(["fmt", "--check", str(path)]) == 1


def test_write_rewrites_atomically_keeping_the_mode(
    messy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    messy.chmod(0o640)
    assert main(["fmt", "--write", str(messy)]) == 0
    assert messy.read_text(encoding="utf-8") == CANONICAL
    assert stat.S_IMODE(messy.stat().st_mode) == 0o640
    assert sorted(p.name for p in messy.parent.iterdir()) == ["messy.pug"]
    assert str(messy) in capsys.readouterr().err
    assert main(["fmt", "--check", str(messy)]) == 0


def test_write_leaves_a_canonical_file_alone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "canonical.pug"
    path.write_text(CANONICAL, encoding="utf-8")
    before = path.stat()
    os.utime(path, ns=(before.st_atime_ns, 1_000_000_000))
    assert main(["fmt", "--write", str(path)]) == 0
    after = path.stat()
    assert (after.st_ino, after.st_mtime_ns) == (before.st_ino, 1_000_000_000)
    assert capsys.readouterr().err == ""


def test_write_and_check_apply_to_each_file(
    tmp_path: Path, messy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    canonical = tmp_path / "canonical.pug"
    canonical.write_text(CANONICAL, encoding="utf-8")
    assert main(["fmt", "--check", str(canonical), str(messy)]) == 1
    err = capsys.readouterr().err
    assert str(messy) in err and str(canonical) not in err
    assert main(["fmt", "--write", str(canonical), str(messy)]) == 0
    assert messy.read_text(encoding="utf-8") == CANONICAL


def test_a_file_that_does_not_build_is_reported_and_not_written(
    tmp_path: Path, messy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.pug"
    bad.write_text("(concepts\n  ((p ^id ?x) :colour red))\n", encoding="utf-8")
    assert main(["fmt", "--write", str(messy), str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:2:" in err and "^" in err
    assert messy.read_text(encoding="utf-8") == MESSY


def test_a_syntax_error_is_located(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "unclosed.pug"
    bad.write_text("(concepts\n  ((p ^id ?x)\n", encoding="utf-8")
    assert main(["fmt", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:2:3: unclosed list" in err


def test_write_and_check_together_is_a_usage_error(
    messy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["fmt", "--write", "--check", str(messy)]) == 2
    assert messy.read_text(encoding="utf-8") == MESSY


def test_golden_text_is_itself_canonical() -> None:
    assert format_file(read_text(CANONICAL)) == CANONICAL


def test_fmt_json_reports_each_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    messy = tmp_path / "messy.pug"
    messy.write_text("(parameters   (gain 1.0))\n", encoding="utf-8")
    assert main(["fmt", "--check", "--json", str(messy), "rover/navigation"]) == 1
    data = json.loads(capsys.readouterr().out)
    assert data["schema_version"] == SCHEMA_VERSION
    assert [f["canonical"] for f in data["files"]] == [False, True]
    assert all(len(f["sha256"]) == 64 for f in data["files"])
    assert main(["fmt", "--write", "--json", str(messy)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["files"][0]["written"] is True
    assert messy.read_text(encoding="utf-8") == "(parameters\n  (gain 1.0))\n"
