"""``--trace FILE.jsonl`` and ``--trace-level``: a run's events, bracketed.

Every trace opens with a ``run_started`` event (command, schema and pugu
versions, trace level, inputs with content hashes, settings) and closes
with ``run_finished``. ``--trace-level plan|sim|all`` chooses how much is
kept (`pugu.trace.events.TraceLevel`); the tracer filters, so the engines
never know the level.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any, TextIO

import click

from pugu import __version__
from pugu.cli.options import SCHEMA_VERSION, inputs
from pugu.cli.options import settings_json as settings_json  # re-exported
from pugu.errors import PugScenarioError
from pugu.files import create_new, output_target, path_error, path_shown, reason
from pugu.kb.load import Problem
from pugu.trace.events import Event, RunFinished, RunStarted, TraceLevel
from pugu.trace.tracer import JsonlTracer, NullTracer, Tracer

_LEVEL_KEY = "pugu.trace_level"


def trace_option(function: Any) -> Any:
    """``--trace FILE`` and ``--trace-level LEVEL``.

    The level is not passed to the command: it is kept on the click context,
    where `run_trace` finds it.
    """
    function = click.option(
        "--trace-level",
        type=click.Choice([level.value for level in TraceLevel]),
        default=TraceLevel.ALL.value,
        show_default=True,
        expose_value=False,
        callback=_remember_level,
        help="plan: planner decisions only; sim: plus one summary per "
        "simulation; all: plus every simulated state.",
    )(function)
    return click.option(
        "--trace",
        "trace_path",
        type=click.Path(dir_okay=False, path_type=Path),
        default=None,
        help="Write trace events to FILE, one JSON object per line.",
    )(function)


def _remember_level(ctx: click.Context, param: click.Parameter, value: str) -> str:
    del param
    ctx.meta[_LEVEL_KEY] = TraceLevel(value)
    return value


def _current_level() -> TraceLevel:
    ctx = click.get_current_context(silent=True)
    level = ctx.meta.get(_LEVEL_KEY) if ctx is not None else None
    return level if isinstance(level, TraceLevel) else TraceLevel.ALL


@contextlib.contextmanager
def run_trace(
    path: Path | None,
    command: str,
    problem: Problem,
    level: TraceLevel | None = None,
    announce: bool = True,
) -> Iterator[Tracer]:
    """A tracer for one run; the file always ends with a ``run_finished`` event.

    Events go to ``FILE.part``, renamed to FILE when the run ends, so FILE is
    never a trace cut off in the middle. FILE follows the rules of every
    output (`pugu.files.output_target`: not a device, not an input of the
    run; a link is followed), and ``FILE.part`` is created new, next to
    the file FILE names. The body reports the final status
    with `finish`; an exception is recorded as status ``error`` and re-raised.
    `level` defaults to the command line's ``--trace-level`` (else ``all``).
    A finished trace is named on stderr (``wrote run.jsonl (trace)``) unless
    `announce` is false (a trace the command made for itself).
    """
    if path is None:
        yield NullTracer()
        return
    level = level or _current_level()
    from pugu.cli.written import present, say_wrote  # only --trace writes one

    target = output_target(path, [f.path for f in problem.files])
    before = present([target])
    partial = target.with_name(target.name + ".part")
    with _new_trace(path, partial) as stream:
        tracer = _RunTracer(stream, level, path)
        tracer.emit(
            RunStarted(
                command=command,
                schema_version=SCHEMA_VERSION,
                pugu_version=__version__,
                trace_level=level.value,
                inputs=tuple(inputs(problem)),
                settings=settings_json(problem),
            )
        )
        try:
            yield tracer
        except BaseException as error:
            status = "interrupted" if isinstance(error, KeyboardInterrupt) else "error"
            tracer.emit(RunFinished(status=status, stats={"error": str(error)}))
            stream.close()
            _rename(path, partial, target)
            raise
        tracer.emit(RunFinished(status=tracer.status, stats=tracer.stats))
    _rename(path, partial, target)
    if announce:
        say_wrote(path, "trace", target in before)


def _new_trace(path: Path, partial: Path) -> TextIO:
    """``FILE.part``, a new file (never an existing one or a link's target).

    What is at that name already (the part of a run killed outright, or a
    link someone planted) is removed first; removing a link leaves its
    target alone.
    """
    try:
        try:
            handle = create_new(partial)
        except FileExistsError:
            os.unlink(partial)
            handle = create_new(partial)
    except OSError as exc:
        raise PugScenarioError(
            f"cannot write {path_shown(path)}: cannot create "
            f"{path_shown(partial.name)} in "
            f"{str(partial.parent)!r}: {reason(partial, exc)}"
        ) from None
    return os.fdopen(handle, "w", encoding="utf-8")


def _rename(path: Path, partial: Path, target: Path) -> None:
    try:
        os.replace(partial, target)
    except OSError as exc:
        raise path_error(path, exc) from None


class _RunTracer(JsonlTracer):
    """A JSONL tracer that also carries the run's final status and stats."""

    def __init__(self, stream: Any, level: TraceLevel, path: Path) -> None:
        super().__init__(stream, level)
        self.status = "done"
        self.stats: dict[str, Any] = {}
        self.path = path

    def emit(self, event: Event) -> None:
        """Write `event`; a failed write (a full disk) names the trace file."""
        try:
            super().emit(event)
        except OSError as exc:
            raise path_error(self.path, exc) from None

    def finish(self, status: str, stats: dict[str, Any]) -> None:
        """Set what the closing ``run_finished`` event reports."""
        self.status = status
        self.stats = stats


def finish(tracer: Tracer, status: str, stats: dict[str, Any]) -> None:
    """Tell a run tracer the run's status and stats (ignored by other tracers)."""
    if isinstance(tracer, _RunTracer):
        tracer.finish(status, stats)
