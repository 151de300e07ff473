"""The registry of commands (``pugu --help`` lists them by name, as click does).

Each command's module is imported only when that command runs (or when
``pugu --help`` lists them all), so a command pays for the engines, plots,
sweeps or explanations it uses and for no other's: `LazyCommands` is the
click group that looks them up here.

The collector is paused while a command's modules are imported, and what
exists once they are is frozen (`gc.freeze`): modules, classes, functions and
records made at import live until the process ends, and a collection that
walks them finds nothing to free (about 12 ms of a ``pugu plan`` run, issue
17). Nothing is frozen when the modules were imported already, so a program
that runs commands in-process over and over freezes only once per module.
"""

from __future__ import annotations

import gc
import sys
from collections.abc import Callable

import click


def _check() -> click.Command:
    from pugu.cli.check import check_command

    return check_command


def _fmt() -> click.Command:
    from pugu.cli.fmt import fmt_command

    return fmt_command


def _infer() -> click.Command:
    from pugu.cli.infer import infer_command

    return infer_command


def _simulate() -> click.Command:
    from pugu.cli.simulate import simulate_command

    return simulate_command


def _plan() -> click.Command:
    from pugu.cli.plan import plan_command

    return plan_command


def _run() -> click.Command:
    from pugu.cli.run import run_command

    return run_command


def _evaluate() -> click.Command:
    from pugu.cli.evaluate import evaluate_command

    return evaluate_command


def _explain() -> click.Command:
    from pugu.cli.explain import explain_command

    return explain_command


def _plot() -> click.Command:
    from pugu.cli.plot import plot_command

    return plot_command


def _demo() -> click.Command:
    from pugu.cli.demo import demo_command

    return demo_command


def _list() -> click.Command:
    from pugu.cli.listing import list_command

    return list_command


def _lsp() -> click.Command:
    from pugu.cli.lsp import lsp_command

    return lsp_command


def _sweep() -> click.Command:
    from pugu.cli.sweep import sweep_command

    return sweep_command


def _view() -> click.Command:
    from pugu.cli.view import view_command

    return view_command


def _help() -> click.Command:
    from pugu.cli.help import help_command

    return help_command


COMMANDS: dict[str, Callable[[], click.Command]] = {
    "check": _check,
    "fmt": _fmt,
    "infer": _infer,
    "simulate": _simulate,
    "plan": _plan,
    "run": _run,
    "evaluate": _evaluate,
    "explain": _explain,
    "plot": _plot,
    "demo": _demo,
    "list": _list,
    "sweep": _sweep,
    "lsp": _lsp,
    "view": _view,
    "help": _help,
}
"""Each command's name and what imports it."""

EXAMPLES: dict[str, tuple[str, ...]] = {
    "check": (
        "pugu check rover/rover rover/obstacles",
        "pugu check --strict vacuum/doorway vacuum/recharge",
        "pugu check rover/obstacles --emit generated",
    ),
    "demo": ("pugu demo", "pugu demo -o pictures --json > demo.json"),
    "evaluate": (
        "pugu evaluate rover/navigation --runs 3 --noise 1",
        "pugu evaluate rover/obstacles --runs 2 --set avoid-margin=0.2 --json",
    ),
    "explain": (
        "pugu plan rover/obstacles --trace run.jsonl",
        "pugu explain run.jsonl",
        'pugu explain run.jsonl --why "(avoid-on-left R1 O1)"',
    ),
    "fmt": (
        "pugu fmt rover/navigation > navigation.pug",
        "pugu fmt --check rover/rover navigation.pug",
        "pugu fmt --write navigation.pug",
    ),
    "infer": ("pugu infer rover/obstacles", "pugu infer vacuum/recharge --json"),
    "list": ("pugu list", "pugu list --json"),
    "lsp": ("pugu lsp", "pugu lsp --stdio"),
    "plan": (
        "pugu plan rover/obstacles",
        "pugu plan rover/delivery --detail --set max-solutions=1",
        "pugu plan rover/selection --trace selection.jsonl --json > plan.json",
    ),
    "plot": (
        "pugu plot rover/obstacles -o obstacles.png",
        'pugu plot rover/obstacles --compare "(move-to R1 O3)" -o figure1.png',
        "pugu plot run.jsonl --series -o run-series.png",
    ),
    "run": (
        "pugu run rover/obstacles -o run.png",
        "pugu run rover/obstacles --noise 1 --seed 4 --set avoid-margin=0.2 --json",
    ),
    "simulate": (
        'pugu simulate rover/navigation --intention "(turn-to-oblique R1 O1)"',
        'pugu simulate rover/obstacles --intention "(move-to R1 O3)" --json',
        "pugu simulate rover/selection --plan plan.json",
    ),
    "sweep": ("pugu sweep rover/rover", "pugu sweep report rover.sqlite --by seed"),
    "sweep run": (
        "pugu sweep run rover/rover --workers 2 -o results.sqlite",
        "pugu sweep rover/rover --retry-errors",
    ),
    "sweep report": (
        "pugu sweep report rover.sqlite",
        "pugu sweep report rover.sqlite --by avoid-gain --csv cells.csv",
    ),
    "view": ("pugu view run.jsonl", "pugu view rover/obstacles -o obstacles.html"),
    "help": ("pugu help plan", "pugu help sweep report"),
}
"""Two or three command lines for each command's ``--help`` (`with_examples`),
in an order that runs in an empty folder (tests/cli/test_help.py runs them)."""


class LazyCommands(click.Group):
    """A click group whose commands (`COMMANDS`) are imported when needed.

    The list of commands in ``pugu --help`` shows each one's whole first
    sentence (click cuts it at the width left on the line).
    """

    def list_commands(self, ctx: click.Context) -> list[str]:
        """The command names, sorted (as click lists registered commands)."""
        return sorted(COMMANDS)

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        """The command called `cmd_name`, imported now; None if there is none."""
        make = COMMANDS.get(cmd_name)
        return None if make is None else with_examples(cmd_name, imported(make))

    def format_commands(
        self, ctx: click.Context, formatter: click.HelpFormatter
    ) -> None:
        """The commands and their whole summaries, wrapped, not cut."""
        rows = []
        for name in self.list_commands(ctx):
            command = self.get_command(ctx, name)
            if command is not None and not command.hidden:
                rows.append((name, command.get_short_help_str(limit=1_000)))
        with formatter.section("Commands"):
            formatter.write_dl(rows)


def with_examples(name: str, command: click.Command) -> click.Command:
    """`command` with its `EXAMPLES` as its help's epilog (its subcommands' too).

    The examples are one paragraph that click prints as it is (it opens with
    click's no-rewrap marker, a backspace line), under ``Examples:``.
    """
    examples = EXAMPLES.get(name)
    if examples and command.epilog is None:
        command.epilog = "\b\nExamples:\n" + "\n".join(f"  {e}" for e in examples)
    if isinstance(command, click.Group):
        for sub, subcommand in command.commands.items():
            with_examples(f"{name} {sub}", subcommand)
    return command


def imported(make: Callable[[], click.Command]) -> click.Command:
    """``make()``, which imports a command, with the collector paused meanwhile.

    If it imported modules, everything alive then is frozen (moved out of the
    collector's generations for good); the collector's state is restored.
    """
    if not gc.isenabled():
        return make()
    before = len(sys.modules)
    gc.disable()
    try:
        return make()
    finally:
        if len(sys.modules) != before:
            gc.freeze()
        gc.enable()
