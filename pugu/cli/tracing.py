"""``--trace FILE.jsonl``: a run's events, bracketed by start and finish events."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from dataclasses import fields
from pathlib import Path
from typing import Any

import click

from pugu import __version__
from pugu.kb.load import Problem
from pugu.trace.events import RunFinished, RunStarted
from pugu.trace.tracer import JsonlTracer, NullTracer, Tracer


def trace_option(function: Any) -> Any:
    """``--trace FILE``: write every trace event as one JSON line."""
    return click.option(
        "--trace",
        "trace_path",
        type=click.Path(dir_okay=False, path_type=Path),
        default=None,
        help="Write trace events to FILE, one JSON object per line.",
    )(function)


def settings_json(problem: Problem) -> dict[str, Any]:
    """The settings in force, parameters included, as JSON values."""
    settings = problem.settings
    values: dict[str, Any] = {
        f.name: getattr(settings, f.name) for f in fields(settings)
    }
    values["parameters"] = dict(sorted(settings.parameters.items()))
    return values


@contextlib.contextmanager
def run_trace(path: Path | None, command: str, problem: Problem) -> Iterator[Tracer]:
    """A tracer for one run; the file always ends with a ``run_finished`` event.

    Events go to ``FILE.part``, renamed to FILE when the run ends, so FILE is
    never a trace cut off in the middle. The body reports the final status
    with `finish`; an exception is recorded as status ``error`` and re-raised.
    """
    if path is None:
        yield NullTracer()
        return
    partial = path.with_name(path.name + ".part")
    with partial.open("w", encoding="utf-8") as stream:
        tracer = _RunTracer(stream)
        tracer.emit(
            RunStarted(
                command=command,
                pugu_version=__version__,
                inputs=tuple(
                    {"file": f.path.name, "sha256": f.sha256} for f in problem.files
                ),
                settings=settings_json(problem),
            )
        )
        try:
            yield tracer
        except BaseException as error:
            tracer.emit(RunFinished(status="error", stats={"error": str(error)}))
            stream.close()
            os.replace(partial, path)
            raise
        tracer.emit(RunFinished(status=tracer.status, stats=tracer.stats))
    os.replace(partial, path)


class _RunTracer(JsonlTracer):
    """A JSONL tracer that also carries the run's final status and stats."""

    def __init__(self, stream: Any) -> None:
        super().__init__(stream)
        self.status = "done"
        self.stats: dict[str, Any] = {}

    def finish(self, status: str, stats: dict[str, Any]) -> None:
        """Set what the closing ``run_finished`` event reports."""
        self.status = status
        self.stats = stats


def finish(tracer: Tracer, status: str, stats: dict[str, Any]) -> None:
    """Tell a run tracer the run's status and stats (ignored by other tracers)."""
    if isinstance(tracer, _RunTracer):
        tracer.finish(status, stats)
