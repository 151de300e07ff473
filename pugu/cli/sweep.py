"""``pugu sweep SPEC`` runs a sweep; ``pugu sweep report DB`` reports on one.

A sweep's cells run on a local process pool (``--workers N``, default one
per CPU) or on a Dask cluster (``--cluster tcp://HOST:8786``, with
``pip install 'pugu[dist]'``); results go to an SQLite file (``--db``,
default the sweep file's name with ``.sqlite``; ``-o/--output`` is the same
option). Exit codes: 0 every cell
ran without error; 1 some cells errored or could not run; 2 a bad sweep
file, database or option; 130 interrupted, 143 terminated (finished cells
are kept, and running the sweep again resumes it). See docs/sweeps.md.
"""

from __future__ import annotations

import contextlib
import importlib
import os
import sys
from collections.abc import Iterator, Sequence
from concurrent.futures import Executor
from pathlib import Path
from typing import Any

import click
from rich.console import Console

from pugu.cli.options import emit_json, json_option
from pugu.cli.written import present, say_wrote
from pugu.errors import PugError
from pugu.files import refuse_inputs, write_atomic
from pugu.sweep.pool import LocalPool
from pugu.sweep.progress import ProgressDisplay
from pugu.sweep.report import (
    METRICS,
    cell_table,
    check_names,
    csv_text,
    group_json,
    group_rows,
    group_table,
    parameter_names,
    row_json,
    row_label,
    sort_rows,
)
from pugu.sweep.runner import NullObserver, SweepObserver, SweepOutcome, run_sweep
from pugu.sweep.spec import Sweep, load_sweep
from pugu.sweep.store import CellRow, open_store

SHOWN_ERRORS = 10
"""Most errored cells the run summary lists (the report shows them all)."""


class _SweepGroup(click.Group):
    """A group whose first argument, when not a subcommand, is run's SPEC."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        if (
            args
            and args[0] not in self.commands
            and args[0] not in (ctx.help_option_names)
        ):
            args = ["run", *args]
        return super().parse_args(ctx, args)


@click.group("sweep", cls=_SweepGroup)
def sweep_command() -> None:
    """Run sweeps of many planning cells, and report on their results.

    pugu sweep SPEC runs the sweep file SPEC (short for pugu sweep run SPEC);
    pugu sweep report DB prints the results database DB.
    """


@sweep_command.command("run")
@click.argument("spec")
@click.option(
    "--workers",
    type=click.IntRange(1, 4096),
    default=None,
    help="Local worker processes (default: one per CPU).",
)
@click.option(
    "--cluster",
    metavar="tcp://HOST:8786",
    default=None,
    help="Run the cells on this Dask scheduler (needs pugu[dist]).",
)
@click.option(
    "-o",
    "--output",
    "--db",
    "db",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Results database (default: next to SPEC, named like it, .sqlite).",
)
@click.option("--retry-errors", is_flag=True, help="Run errored cells again.")
@json_option
def run_command(
    spec: str,
    workers: int | None,
    cluster: str | None,
    db: Path | None,
    retry_errors: bool,
    as_json: bool,
) -> int:
    """Run every cell of the sweep file SPEC not already in the database.

    SPEC is a path or a shipped sweep such as rover/rover. Exit 0 every cell
    ran cleanly; 1 some errored or could not run; 2 bad input; 130
    interrupted (run again to resume).
    """
    if workers is not None and cluster is not None:
        raise click.UsageError("give --workers or --cluster, not both")
    sweep = load_sweep(spec)
    path = db or sweep.default_db
    refuse_inputs([path], [sweep.path])  # before a worker starts
    before = present([path])
    with (
        _executor(workers, cluster) as (executor, window, where),
        open_store(path, create=True, inputs=[sweep.path]) as store,
        _observer(sweep) as observer,
    ):
        outcome = run_sweep(
            sweep,
            store,
            executor,
            window=window,
            observer=observer,
            retry_errors=retry_errors,
        )
    # a sweep run again adds to its database: it replaces nothing
    say_wrote(path, "results" if path not in before else "results, added to it")
    if as_json:
        emit_json(_outcome_json(sweep, outcome, path))
    else:
        _print_outcome(sweep, outcome, path, where)
    return 1 if outcome.errors or outcome.lost else 0


@contextlib.contextmanager
def _executor(
    workers: int | None, cluster: str | None
) -> Iterator[tuple[Executor, int, str]]:
    """The executor cells run on, how many may be in flight, and its name."""
    if cluster is not None:
        with _dask_executor(cluster) as found:
            yield found
        return
    count = workers or _cpus()
    pool = LocalPool(count)
    try:
        yield pool, 2 * count, f"{count} local processes"
    except BaseException:
        pool.stop()
        raise
    pool.shutdown(wait=True)


def _cpus() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


@contextlib.contextmanager
def _dask_executor(address: str) -> Iterator[tuple[Executor, int, str]]:
    try:
        distributed: Any = importlib.import_module("distributed")
    except ImportError:
        raise PugError(
            "--cluster needs Dask: pip install 'pugu[dist]' (on this machine and "
            "on every worker)"
        ) from None
    try:
        client = distributed.Client(address, timeout="10s")
    except (OSError, TimeoutError, ValueError) as error:
        raise PugError(
            f"cannot connect to the Dask scheduler at {address}: {error}: expected "
            "a running scheduler (dask scheduler) at tcp://HOST:PORT"
        ) from None
    try:
        threads = sum(client.nthreads().values())
        executor: Executor = client.get_executor()
        where = f"Dask cluster {address} ({len(client.nthreads())} workers)"
        yield executor, 2 * max(1, threads), where
    finally:
        client.close()


@contextlib.contextmanager
def _observer(sweep: Sweep) -> Iterator[SweepObserver]:
    """A progress bar on a terminal; nothing when standard error is piped."""
    if not sys.stderr.isatty():
        yield NullObserver()
        return
    with ProgressDisplay(Console(stderr=True), sweep.name) as display:
        yield display


def _outcome_json(sweep: Sweep, outcome: SweepOutcome, db: Path) -> dict[str, Any]:
    return {
        "sweep": sweep.name,
        "db": str(db),
        "cells": outcome.cells,
        "ran": outcome.ran,
        "skipped": outcome.skipped,
        "errors": [
            {"key": r.key, "status": r.status, "message": r.message}
            for r in sort_rows(outcome.errors)
        ],
        "lost": [{"key": c.key, "reason": reason} for c, reason in outcome.lost],
        "seconds": outcome.seconds,
    }


def _print_outcome(sweep: Sweep, outcome: SweepOutcome, db: Path, where: str) -> None:
    ran = f"{outcome.ran} ran"
    if outcome.ran and outcome.seconds > 0:
        rate = outcome.ran / outcome.seconds
        ran += f" in {outcome.seconds:.1f} s ({rate:.1f} cells/s) on {where}"
    click.echo(
        f"{sweep.name}: {outcome.cells} cells: {ran}; {outcome.skipped} already "
        f"finished; {len(outcome.errors)} errors; {len(outcome.lost)} not run"
    )
    for row in sort_rows(outcome.errors)[:SHOWN_ERRORS]:
        first = (row.message or "").partition("\n")[0]
        click.echo(f"  error: {row_label(row)}: {first}")
    if len(outcome.errors) > SHOWN_ERRORS:
        click.echo(f"  ... and {len(outcome.errors) - SHOWN_ERRORS} more errors")
    for cell, reason in outcome.lost[:SHOWN_ERRORS]:
        click.echo(f"  not run: {cell.label}: {reason}")
    if outcome.lost:
        click.echo("  (run the sweep again to run the cells that did not run)")
    click.echo(f"results: {db} (pugu sweep report {db})")


@sweep_command.command("report")
@click.argument("db", type=click.Path(dir_okay=False, path_type=Path))
@click.option(
    "--by",
    multiple=True,
    metavar="NAME",
    help="Group by scenario, job, seed, status or an override (repeatable).",
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(path_type=Path),
    default=None,
    help="Write a PNG plot of METRIC against X, a line per scenario.",
)
@click.option(
    "--x",
    "x_name",
    metavar="NAME",
    default=None,
    help="The plot's x parameter (default: the first --by override).",
)
@click.option(
    "--metric",
    type=click.Choice(list(METRICS)),
    default=None,
    help="What the plot shows (default: the first of "
    + ", ".join(METRICS)
    + " that the cells measured: average utility for plan jobs, success for run).",
)
@click.option(
    "--csv",
    "csv_path",
    type=click.Path(path_type=Path),
    default=None,
    help="Write every cell as CSV to this file.",
)
@json_option
def report_command(
    db: Path,
    by: tuple[str, ...],
    plot_path: Path | None,
    x_name: str | None,
    metric: str | None,
    csv_path: Path | None,
    as_json: bool,
) -> int:
    """Print the cells in DB, or groups of them (--by); export and plot them.

    Exit 0; 2 when DB is not a results database or a name is unknown.
    """
    refuse_inputs([plot_path, csv_path], [db])
    with open_store(db, create=False) as store:
        rows = sort_rows(store.rows())
    check_names(rows, by)
    before = present([plot_path, csv_path])
    if plot_path is not None:
        from pugu.sweep.plot import plot_png

        x = x_name or _default_x(rows, by)
        shown = metric or _default_metric(rows)
        write_atomic(plot_path, plot_png(rows, x, shown, by))
        say_wrote(plot_path, "plot", plot_path in before)
    if csv_path is not None:
        write_atomic(csv_path, csv_text(rows))
        say_wrote(csv_path, "csv", csv_path in before)
    if as_json:
        body: dict[str, Any] = {"db": str(db), "by": list(by)}
        if by:
            body["groups"] = [group_json(g, by) for g in group_rows(rows, by)]
        else:
            body["cells"] = [row_json(r) for r in rows]
        emit_json(body)
        return 0
    console = Console(width=None if sys.stdout.isatty() else 160)
    console.print(group_table(group_rows(rows, by), by) if by else cell_table(rows))
    return 0


def _default_metric(rows: Sequence[CellRow]) -> str:
    """The first metric some cell measured (average utility when none did)."""
    for name in METRICS:
        if any(getattr(row, name) is not None for row in rows):
            return name
    return "average_utility"


def _default_x(rows: list[Any], by: tuple[str, ...]) -> str:
    names = parameter_names(rows)
    for name in (*by, *names):
        if name in names or name == "seed":
            return name
    raise PugError("nothing to plot against: the cells have no overrides; give --x")
