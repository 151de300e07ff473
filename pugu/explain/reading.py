"""Reading a trace: JSON lines to typed events, with located errors.

Every line must be one JSON object that the trace schema accepts
(`pugu.trace.schema`); the first must be ``run_started``, nothing may follow
``run_finished``, and a second ``run_started`` is an error. A trace without
``run_finished`` (a run still going, or one that was killed: ``FILE.part``)
is read as *incomplete*, and a last line cut off in the middle of writing
is dropped and marked. ``state`` events are validated and counted but not
kept: no explanation needs them, and they are most of a large trace.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TypeVar

from pugu.errors import PugError, PugScenarioError
from pugu.inputs import DATA_MAX_BYTES, InputTooLarge, read_lines
from pugu.jsondata import DataError, loads
from pugu.trace.events import (
    Event,
    RunFinished,
    RunStarted,
    StateSimulated,
    event_from_json,
)
from pugu.trace.schema import check_event

E = TypeVar("E", bound=Event)

READABLE_VERSIONS = (1, 2, 3)
"""The trace schema versions this pugu reads (an earlier trace lacks what
later versions added: see `pugu.cli.options.SCHEMA_VERSION`)."""


class TraceError(PugError):
    """A trace file that cannot be read: ``file:line: what is wrong``.

    `line` is None for a problem with the whole file (it cannot be opened).
    """

    exit_code = 2

    def __init__(
        self, path: str, line: int | None, message: str, column: int | None = None
    ) -> None:
        super().__init__(message)
        self.path = path
        self.line = line
        self.column = column

    def render(self) -> str:
        """``file:line: message`` (no excerpt: trace lines are long)."""
        where = self.path if self.line is None else f"{self.path}:{self.line}"
        if self.line is not None and self.column is not None:
            where += f":{self.column}"
        return f"{where}: {self.message}"


@dataclass(frozen=True, slots=True, kw_only=True)
class Trace:
    """The events of one trace file, in order, without the state events."""

    path: str
    started: RunStarted
    events: tuple[Event, ...]
    finished: RunFinished | None
    states: int  # state events read (validated, not kept)
    cut: bool  # the last line was cut off in the middle and dropped

    @property
    def complete(self) -> bool:
        """Whether the run's ``run_finished`` event is there."""
        return self.finished is not None

    def of(self, kind: type[E]) -> list[E]:
        """The events of one class, in order."""
        return [e for e in self.events if isinstance(e, kind)]


def read_trace(path: Path) -> Trace:
    """Read and check the trace at `path`; raise `TraceError` when it is bad."""
    order = TraceOrder(str(path))
    for number, raw in trace_lines(path):
        event = event_of(order.name, number, raw)
        if event is None:
            order.cut = True
            break
        order.add(number, event)
    return order.trace()


@dataclass(slots=True)
class TraceOrder:
    """A trace's events as they are read, checked for their order.

    ``run_started`` first and once, nothing after ``run_finished``; state
    events are counted (`states`), not kept. `pugu.view.index` reads state
    lines itself and counts them here too.
    """

    name: str
    events: list[Event] = field(default_factory=list)
    started: RunStarted | None = None
    finished: RunFinished | None = None
    states: int = 0
    cut: bool = False

    def add(self, number: int, event: Event) -> None:
        """Take the event of line `number`; a `TraceError` if out of order."""
        name = self.name
        if self.started is None and not isinstance(event, RunStarted):
            raise TraceError(name, number, f"expected run_started, found {event.kind}")
        if self.finished is not None:
            raise TraceError(name, number, f"{event.kind} event after run_finished")
        if isinstance(event, RunStarted):
            if self.started is not None:
                raise TraceError(name, number, "a second run_started event")
            self.started = event
        elif isinstance(event, RunFinished):
            self.finished = event
        elif isinstance(event, StateSimulated):
            self.states += 1
            return
        self.events.append(event)

    def trace(self) -> Trace:
        """The trace read; a `TraceError` if it has no ``run_started``."""
        if self.started is None:
            raise TraceError(self.name, 1, "empty trace: expected a run_started event")
        return Trace(
            path=self.name,
            started=self.started,
            events=tuple(self.events),
            finished=self.finished,
            states=self.states,
            cut=self.cut,
        )


def trace_lines(path: Path) -> Iterator[tuple[int, bytes]]:
    """``(number, bytes)`` of each line of the trace at `path`, newline kept.

    Through `pugu.inputs.read_lines`: a regular file only, and at most
    `DATA_MAX_BYTES` of it; a `TraceError` naming the file otherwise.
    """
    try:
        yield from enumerate(read_lines(path, DATA_MAX_BYTES, "trace"), 1)
    except InputTooLarge:
        raise  # a resource limit (exit 3), named as such
    except PugScenarioError as error:
        raise TraceError(str(path), None, error.message) from None


def event_of(name: str, number: int, raw: bytes) -> Event | None:
    """The event on line `number` (bytes, newline kept), checked by the schema.

    None for a last line cut off while it was written (no newline, not JSON).
    """
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise TraceError(name, number, "not UTF-8 text") from None
    if number == 1:
        text = text.removeprefix("\ufeff")
    return _event(name, number, text, not text.endswith("\n"))


def state_of(name: str, raw: bytes, number: int | None = None) -> dict[str, Any]:
    """A state line's data, read within bounds and checked by the schema.

    `number` is the line's number in the file, for the error (when known).
    """
    try:
        data = loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise TraceError(name, number, f"a state line is not JSON: {error}") from None
    except DataError as error:
        raise TraceError(name, number, error.message) from None
    problem = check_event(data)
    if problem is not None or not isinstance(data, dict):
        raise TraceError(name, number, problem or "a state line is not an object")
    return data


def _event(name: str, number: int, text: str, last: bool) -> Event | None:
    """The event on one line; None for a last line cut off while written."""
    try:
        data = loads(text)
    except json.JSONDecodeError as error:
        if last and text.strip():
            return None
        raise TraceError(name, number, f"not a JSON object: {error.msg}") from None
    except DataError as error:
        raise TraceError(name, number, error.message, error.column) from None
    if isinstance(data, dict) and data.get("event") == "run_started":
        version = data.get("schema_version")
        if isinstance(version, int) and version not in READABLE_VERSIONS:
            raise TraceError(
                name,
                number,
                f"trace schema version {version}: this pugu reads versions "
                f"{', '.join(map(str, READABLE_VERSIONS))}",
            )
    problem = check_event(data)
    if problem is not None:
        raise TraceError(name, number, problem)
    return event_from_json(data)
