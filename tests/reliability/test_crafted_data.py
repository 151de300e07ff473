"""Crafted data files: well-formed, hostile traces and saved plans (issue 23, item 9).

A trace or a ``pugu plan --json`` file from someone else may hold integers
too large for a float, integers of more than 4,300 digits (which Python
refuses to convert), ``NaN`` or ``1e999``, very long strings, or a problem
file name that is a long or a relative path. Every reader (``pugu explain``,
``pugu plot`` from a trace, ``--plan`` in ``plot`` and ``simulate``) refuses
them as bad input, at the file, line and column (exit 2), never as an
internal error. Results databases are checked in tests/sweep.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from pugu.cli import main  # noqa: E402
from pugu.jsondata import DataError, loads  # noqa: E402


@pytest.fixture(scope="module")
def source_trace(tmp_path_factory: pytest.TempPathFactory) -> str:
    """The trace of planning rover/navigation, as text."""
    path = tmp_path_factory.mktemp("source") / "t.jsonl"
    assert main(["plan", "rover/navigation", "--trace", str(path)]) == 0
    return path.read_text(encoding="utf-8")


@pytest.fixture
def crafted_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder for files broken on purpose (not checked against the schema)."""
    return tmp_path_factory.mktemp("crafted")


def _settings(value: str) -> Callable[[str], str]:
    return lambda text: text.replace('"step_limit": 500', f'"step_limit": {value}', 1)


def _name(name: str) -> Callable[[str], str]:
    return lambda text: text.replace('"file": "navigation.pug"', f'"file": "{name}"', 1)


CRAFTED = [
    (
        "int too large for a float",
        _settings(str(10**400)),
        "found an integer of 401 digits",
    ),
    ("5000 digits", _settings("9" * 5000), "found an integer of 5000 digits"),
    ("NaN", _settings("NaN"), "found NaN, not a finite number"),
    ("Infinity", _settings("-Infinity"), "found -Infinity, not a finite number"),
    ("1e999", _settings("1e999"), "found 1e999, not a finite number"),
    ("long name", _name("a" * 5000 + ".pug"), "inputs[1].file: 'aaaaa"),
    ("a path", _name("../../etc/passwd"), "inputs[1].file: '../../etc/passwd'"),
    ("long string", _name("b" * 1_000_001), "a string of 1000001 characters"),
    ("deep", _settings("[" * 100_000 + "]" * 100_000), "values nested too deeply"),
]


@pytest.mark.parametrize(
    ("change", "message"),
    [c[1:] for c in CRAFTED],
    ids=[c[0] for c in CRAFTED],
)
@pytest.mark.parametrize(
    "command",
    [("explain",), ("plot",), ("plot", "--series")],
    ids=["explain", "plot", "series"],
)
def test_a_crafted_trace_is_bad_input_at_its_line_and_column(
    crafted_dir: Path,
    capsys: pytest.CaptureFixture[str],
    source_trace: str,
    command: tuple[str, ...],
    change: Callable[[str], str],
    message: str,
) -> None:
    crafted = crafted_dir / "crafted.jsonl"
    crafted.write_text(change(source_trace), encoding="utf-8")
    out_png = str(crafted_dir / "out.png")
    extra = ["-o", out_png] if command[0] == "plot" else []
    capsys.readouterr()
    assert main([command[0], str(crafted), *command[1:], *extra]) == 2
    out, err = capsys.readouterr()
    assert out == "" and not Path(out_png).exists()
    assert "internal error" not in err and "Traceback" not in err
    assert f"{crafted}:1" in err and message in err, err[:400]
    assert len(err) < 1000  # a long value is not quoted in full


@pytest.fixture
def saved_plan(capsys: pytest.CaptureFixture[str]) -> str:
    assert main(["plan", "rover/navigation", "--json"]) == 0
    return capsys.readouterr().out


PLAN_CHANGES = [
    ('"steps": 98', f'"steps": {10**400}', "found an integer of 401 digits"),
    ('"steps": 98', f'"steps": {"1" * 5000}', "found an integer of 5000 digits"),
    ('"utility": 10.0', '"utility": NaN', "found NaN, not a finite number"),
    ('"utility": 10.0', '"utility": 1e400', "found 1e400, not a finite number"),
]


@pytest.mark.parametrize(("old", "new", "message"), PLAN_CHANGES)
@pytest.mark.parametrize("command", ["simulate", "plot"])
def test_a_crafted_saved_plan_is_bad_input_at_its_line_and_column(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    saved_plan: str,
    command: str,
    old: str,
    new: str,
    message: str,
) -> None:
    assert old in saved_plan
    path = tmp_path / "plan.json"
    path.write_text(saved_plan.replace(old, new, 1), encoding="utf-8")
    line = saved_plan[: saved_plan.index(old)].count("\n") + 1
    extra = ["-o", str(tmp_path / "out.png")] if command == "plot" else []
    assert main([command, "rover/navigation", "--plan", str(path), *extra]) == 2
    err = capsys.readouterr().err
    assert "internal error" not in err and "Traceback" not in err
    assert f"{path}:{line}:" in err and message in err, err[:400]


def test_the_reader_bounds_numbers_and_strings() -> None:
    assert loads("[9223372036854775807, -9223372036854775807, 1e308]") == [
        2**63 - 1,
        -(2**63 - 1),
        1e308,
    ]
    for text, where in [
        ("[9223372036854775808]", (1, 2)),
        ('{"a":\n  [1, 2e308]}', (2, 7)),
        ("[Infinity]", (1, 2)),
    ]:
        with pytest.raises(DataError) as error:
            loads(text)
        assert (error.value.line, error.value.column) == where
    with pytest.raises(DataError, match="nested too deeply"):
        loads("[" * 100_000 + "]" * 100_000)


@pytest.mark.parametrize(
    "command",
    [("explain",), ("plot",), ("view", "--export")],
    ids=["explain", "plot", "view"],
)
def test_a_trace_naming_a_lone_surrogate_is_no_internal_error(
    crafted_dir: Path,
    capsys: pytest.CaptureFixture[str],
    source_trace: str,
    command: tuple[str, ...],
) -> None:
    """A JSON string may hold ``\\ud800``, which no file name can (found by
    the ``data`` fuzz target: ``pugu view --export`` looked the name up and
    failed to encode it). The name is not looked up as a file, and printed
    as an escape."""
    crafted = crafted_dir / "surrogate.jsonl"
    crafted.write_text(_name("\\ud800")(source_trace), encoding="utf-8")
    out = crafted_dir / ("out.html" if command[0] == "view" else "out.png")
    extra = [] if command[0] == "explain" else [*command[1:], str(out)]
    if command[0] == "plot":
        extra = ["-o", str(out)]
    capsys.readouterr()
    code = main([command[0], str(crafted), *extra])
    printed, err = capsys.readouterr()
    assert "internal error" not in err and "Traceback" not in err, err[:400]
    if command[0] == "plot":  # a plot needs the traced problem: not found
        assert code == 2 and "a file name (no folder) for the traced problem" in err
    else:
        assert code == 0
    if command[0] == "explain":
        assert "inputs: navigation.pug" not in printed and "\\ud800 " in printed
