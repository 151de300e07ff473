"""``pugu view TRACE|SCENARIO``: a run shown in a browser page.

A TRACE (a path ending in ``.jsonl``) is shown as it is; its scenario, found
as ``pugu plot`` finds it (beside the trace, in the current folder or
shipped, checked by content hash), gives the world picture and the best
plan's path. A SCENARIO is planned first, with a trace at level ``all`` in
a temporary folder. ``--export PAGE.html`` writes the page as one file (every
asset and the data inline: it works offline, from anywhere); otherwise the
page is served on 127.0.0.1 at a free port, the browser opened on it
(``--no-open``: only print the address), until the command is interrupted.
The served page reads states on demand and has a panel to re-plan the
scenario with other ``--set`` values. The page itself is `pugu.view`.
``-o/--output PAGE.html`` is the same as ``--export`` (its first spelling).
"""

from __future__ import annotations

import json
import tempfile
import time
from pathlib import Path
from typing import Any

import click

from pugu.cli.options import set_option
from pugu.cli.replay import ranked_run, replay, trace_overrides, trace_problem
from pugu.cli.tracing import finish, run_trace
from pugu.cli.written import present, say_wrote
from pugu.domains import resolve
from pugu.errors import PugError, PugInterrupted, PugScenarioError
from pugu.explain.reading import TraceError
from pugu.files import refuse_inputs, write_atomic
from pugu.kb.load import Problem, load_problem
from pugu.lang.syntax import Value
from pugu.plots.world import Motion, Run, World, intentions_label, place_run, world_of
from pugu.processing import initial_percepts
from pugu.settings import SETTINGS, parse_assignment
from pugu.task import plan_task
from pugu.trace.events import Event, PlansRanked, TraceLevel
from pugu.view.data import page_data
from pugu.view.index import TraceIndex, index_trace
from pugu.view.page import page_html
from pugu.view.serve import Replanner, serve


@click.command("view")
@click.argument("source", metavar="TRACE|SCENARIO")
@click.option(
    "-o",
    "--output",
    "--export",
    "export",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    metavar="PAGE.html",
    help="Write the page as one self-contained HTML file instead of serving it.",
)
@click.option(
    "--no-open",
    is_flag=True,
    help="Serve without opening a browser (print the address only).",
)
@set_option
def view_command(
    source: str, export: Path | None, no_open: bool, sets: tuple[str, ...]
) -> int:
    """Show TRACE, or SCENARIO planned now, in a browser page.

    Exit 0 when the page is written (or the server is stopped), 2 on bad input.
    """
    if source.endswith(".jsonl") and sets:
        raise click.UsageError("a TRACE carries its own settings: leave out --set")
    if export is not None:
        refuse_inputs([export], [Path(source)])
    with tempfile.TemporaryDirectory(prefix="pugu-view-") as folder:
        if source.endswith(".jsonl"):
            trace = Path(source)
            index = index_trace(trace)
            problem, base, note = _traced_problem(trace, index)
            title = trace.name
        else:
            base = [parse_assignment(text) for text in sets]
            problem = load_problem(resolve(source), base)
            trace = Path(folder) / f"{problem.name}.jsonl"
            _plan(problem, trace, TraceLevel.ALL)
            index, note, title = index_trace(trace), "", f"{problem.name} (planned now)"
        read = [] if problem is None else [f.path for f in problem.files]
        read += [trace, Path(source)]  # never written over by the page
        if export is not None:
            refuse_inputs([export], read)
        data = _data(index, problem, title, note, embed=export is not None)
        page = _page(data, trace)
        if export is not None:
            before = present([export])
            write_atomic(export, page, inputs=read)
            say_wrote(export, "page", export in before)
            return 0
        if problem is not None:
            data["replan"] = {
                "scenario": problem.name,
                "sets": list(sets),
                "names": sorted({*SETTINGS, *problem.settings.parameters}),
            }
        if not source.endswith(".jsonl"):
            base = []  # the page's --set lines are the scenario's whole story
        replanner = None if problem is None else _replanner(problem, base)
        return _serve(data, index, replanner, no_open)


def _traced_problem(
    trace: Path, index: TraceIndex
) -> tuple[Problem | None, list[tuple[str, Value]], str]:
    """The trace's scenario and recorded settings, or why it was not found."""
    started = _plain(index.trace.started)
    try:
        return trace_problem(trace, started), trace_overrides(trace, started), ""
    except PugError as error:
        return None, [], f"no world picture: {error.render()}"


def _page(data: dict[str, Any], trace: Path) -> str:
    """The page for `data`; a `TraceError` if a number in it is not finite.

    The trace's own numbers are finite (its reader refuses others), but a
    world picture made from huge ones can overflow.
    """
    try:
        return page_html(data)
    except ValueError as error:  # json.dumps(..., allow_nan=False)
        raise TraceError(
            str(trace), None, f"a number too large to show on the page ({error})"
        ) from None


def _plain(event: Event) -> dict[str, Any]:
    """An event as its trace line reads (lists, not tuples)."""
    plain: dict[str, Any] = json.loads(json.dumps(event.to_json()))
    return plain


def _plan(problem: Problem, trace: Path, level: TraceLevel) -> None:
    with run_trace(trace, "plan", problem, level, announce=False) as tracer:
        result = plan_task(problem, tracer)
        finish(tracer, result.status.value, {"plans": len(result.plans)})


def _data(
    index: TraceIndex, problem: Problem | None, title: str, note: str, embed: bool
) -> dict[str, Any]:
    world: World | None = None
    best: Run | None = None
    if problem is not None:
        world, best, note = _geometry(index, problem)
    return page_data(
        index, title=title, world=world, best=best, world_note=note, embed_states=embed
    )


def _geometry(
    index: TraceIndex, problem: Problem
) -> tuple[World | None, Run | None, str]:
    """The scene and the best plan replayed; or why there is no picture."""
    try:
        world = world_of(initial_percepts(problem))
    except PugScenarioError as error:
        return None, None, error.message
    ranked = [e for e in index.trace.events if isinstance(e, PlansRanked)]
    if not ranked or not ranked[0].plans:
        return world, None, "no ranked plan in this trace"
    try:
        saved = ranked_run(index.path, problem, _plain(ranked[0]))
    except PugError as error:
        return world, None, error.render()
    motions = [
        Motion(intentions_label(r.motion.intentions), r.motion.target, r.steps)
        for r in replay(problem, saved.motions)
    ]
    return world, place_run(world, "best plan", motions), ""


def _replanner(problem: Problem, base: list[tuple[str, Value]]) -> Replanner:
    """Plan `problem`'s scenario again with more ``--set`` values."""
    scenario = problem.files[-1].path

    def again(sets: list[str]) -> dict[str, Any]:
        overrides = base + [parse_assignment(text) for text in sets]
        again = load_problem(scenario, overrides)
        with tempfile.TemporaryDirectory(prefix="pugu-view-") as folder:
            trace = Path(folder) / f"{again.name}.jsonl"
            _plan(again, trace, TraceLevel.PLAN)
            index = index_trace(trace)
            data = _data(index, again, f"{again.name} re-planned", "", embed=True)
        data["replan"] = {"scenario": again.name, "sets": sets}
        return data

    return again


def _serve(
    data: dict[str, Any], index: TraceIndex, replanner: Replanner | None, no_open: bool
) -> int:
    server = serve(data, index, replanner)
    click.echo(f"serving {data['title']} at {server.url} (interrupt to stop)")
    if not no_open:
        import webbrowser  # only a served page opens a browser

        webbrowser.open(server.url)
    try:
        while True:
            time.sleep(3600)
    except (PugInterrupted, KeyboardInterrupt):
        return 0
    finally:
        server.shutdown()
        server.server_close()
