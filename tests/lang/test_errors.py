"""Error messages as golden data: every kind of bad input, rendered exactly.

Each ``data/bad/NAME.pug`` (with auxiliary files in subfolders) is checked
from inside the data folder, so messages name files relatively; absolute
paths the loader resolves are cut back to the same form. ``NAME.expected``
holds every rendered diagnostic. Cases too big to commit are generated in a
temporary folder. Refresh with ``pytest --update-golden``.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest

from pugu.cli import main
from pugu.cli.check import check_file

DATA = Path(__file__).parent / "data" / "bad"


def _write_too_big(folder: Path) -> Path:
    path = folder / "too-big.pug"
    with path.open("wb") as out:
        out.truncate(10_000_001)  # one byte past the reader's 10 MB limit
    return path


GENERATED: dict[str, Callable[[Path], Path]] = {"too-big": _write_too_big}
"""Cases written at test time instead of committed."""

EXIT_CODES = {
    "id-count-differs": 0,
    "misspelt-change": 0,
    "missing-knowledge": 2,
    "target-variable": 0,
    "too-big": 3,
    "too-deep": 3,
    "warnings-only": 0,
}
"""The exit code of ``pugu check`` for each case; 1 (problems found) otherwise."""

CASES = sorted({p.stem for p in DATA.glob("*.pug")} | set(GENERATED))


@pytest.fixture
def case(
    request: pytest.FixtureRequest, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> str:
    """The case's file name, relative to the working folder it is checked from."""
    name: str = request.param
    folder = tmp_path if name in GENERATED else DATA
    if name in GENERATED:
        GENERATED[name](tmp_path)
    monkeypatch.chdir(folder)
    return f"{name}.pug"


def normalise(text: str) -> str:
    """`text` with the absolute data folder cut from the paths it names."""
    for folder in {str(DATA), str(DATA.resolve())}:
        text = text.replace(folder + os.sep, "")
    return text


def rendered(name: str) -> str:
    report = check_file(name)
    return normalise("".join(d.render() + "\n" for d in report.diagnostics))


def test_there_are_enough_kinds_of_bad_input() -> None:
    assert len(CASES) >= 15


@pytest.mark.parametrize("case", CASES, indirect=True)
def test_message_matches_golden(case: str, update_golden: bool) -> None:
    golden = DATA / case.replace(".pug", ".expected")
    text = rendered(case)
    if update_golden:
        golden.write_text(text, encoding="utf-8")
    assert golden.exists(), f"no golden file {golden.name}; run --update-golden"
    assert text == golden.read_text(encoding="utf-8")


@pytest.mark.parametrize("case", CASES, indirect=True)
def test_check_command_exits_with_the_documented_code(
    case: str, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["check", case])
    out, err = capsys.readouterr()
    assert code == EXIT_CODES.get(case.removesuffix(".pug"), 1)
    assert "Traceback" not in out + err
    assert normalise(out).startswith(rendered(case))


@pytest.mark.parametrize("case", CASES, indirect=True)
def test_every_checker_message_says_what_was_expected(case: str) -> None:
    for diagnostic in check_file(case).diagnostics:
        assert diagnostic.span is not None
        if diagnostic.code[1] != "0":  # E0xx are the reader's and builder's
            assert ": expected " in diagnostic.message
