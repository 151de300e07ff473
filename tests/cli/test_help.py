"""``--help`` of every command: whole summaries, examples that run, ``pugu help``.

The list of commands shows each one's whole first sentence; each command's
help ends with two or three examples (`pugu.cli.commands.EXAMPLES`), and
the examples run as shown, in order, in an empty folder; ``pugu help
COMMAND`` prints what ``pugu COMMAND --help`` prints (issue 24).
"""

from __future__ import annotations

import shlex
from pathlib import Path

import click
import pytest

from pugu.cli import cli, main
from pugu.cli.commands import COMMANDS, EXAMPLES

SERVES = {"pugu lsp", "pugu lsp --stdio", "pugu view run.jsonl"}
"""Examples that start a server and run until stopped: not run here."""

SLOW = ("pugu demo", "pugu sweep", "pugu evaluate")
"""Examples that take many seconds (run with the slow tests)."""


def _out(capsys: pytest.CaptureFixture[str], *args: str) -> str:
    capsys.readouterr()
    assert main(list(args)) == 0
    return capsys.readouterr().out


def _paths() -> list[str]:
    """Every command, and every subcommand of a group, as ``sweep report``."""
    return [*COMMANDS, "sweep run", "sweep report"]


def test_every_command_and_subcommand_has_two_or_three_examples() -> None:
    assert set(EXAMPLES) == set(_paths())
    for path, examples in EXAMPLES.items():
        assert 2 <= len(examples) <= 3, path
        own = [e for e in examples if e.startswith(f"pugu {path.split()[0]}")]
        assert len(own) >= 2, path  # explain's first makes the trace it reads


@pytest.mark.parametrize("path", _paths())
def test_help_ends_with_the_examples(
    path: str, capsys: pytest.CaptureFixture[str]
) -> None:
    out = _out(capsys, *path.split(), "--help")
    shown = out.split("\n  Examples:\n", 1)[1]
    assert shown == "".join(f"    {e}\n" for e in EXAMPLES[path])


@pytest.mark.parametrize("path", _paths())
def test_pugu_help_command_is_command_help(
    path: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _out(capsys, "help", *path.split()) == _out(capsys, *path.split(), "-h")


def test_pugu_help_alone_lists_the_commands(capsys: pytest.CaptureFixture[str]) -> None:
    assert _out(capsys, "help") == _out(capsys, "--help")


def test_the_command_list_shows_whole_summaries(
    capsys: pytest.CaptureFixture[str],
) -> None:
    listed = " ".join(_out(capsys, "--help").split("Commands:\n", 1)[1].split())
    assert "..." not in listed
    for name in COMMANDS:
        command = cli.get_command(click.Context(cli), name)
        assert command is not None and command.help is not None
        summary = " ".join(command.help.split("\n\n")[0].split())
        assert f"{name} {summary}" in listed
    assert (
        "fmt Print each FILE (a path or a shipped name like rover/navigation) "
        "canonically." in listed
    )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["help", "plna"], "No such command 'plna'"),
        (["help", "list", "all"], "pugu list has no subcommands"),
        (["help", "sweep", "rport"], "No such command 'rport'"),
    ],
)
def test_pugu_help_of_no_command_is_a_usage_error(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(args) == 2
    assert message in capsys.readouterr().err


def _examples(slow: bool) -> list[str]:
    lines = [e for path in _paths() for e in EXAMPLES[path] if e not in SERVES]
    return [e for e in lines if e.startswith(SLOW) == slow]


def _run_in_order(
    lines: list[str], folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for line in lines:
        command, _, saved = line.partition(" > ")
        capsys.readouterr()
        code = main(shlex.split(command)[1:])
        out, err = capsys.readouterr()
        assert code == 0, f"{line}\n{out[-1500:]}\n{err[-1500:]}"
        if saved:
            (folder / saved).write_text(out, encoding="utf-8")


def test_the_examples_run_as_shown(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    lines = _examples(slow=False)
    # what some examples read is written by the examples of plan and explain
    first = [e for e in lines if "--trace" in e]
    first += [e for e in lines if "> plan.json" in e]
    _run_in_order(first + [e for e in lines if e not in first], tmp_path, capsys)
    assert (tmp_path / "figure1.png").is_file() and (tmp_path / "run.png").is_file()


@pytest.mark.slow
def test_the_slow_examples_run_as_shown(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    lines = _examples(slow=True)
    run_first = [e for e in lines if e.startswith("pugu sweep rover/rover")]
    _run_in_order(
        run_first + [e for e in lines if e not in run_first], tmp_path, capsys
    )
    assert (tmp_path / "cells.csv").is_file()
