"""Tracers: where engines send their events.

`NullTracer` drops everything (and tells engines not to build events),
`ListTracer` keeps them for tests, and `JsonlTracer` writes one JSON object
per line, each line written whole and flushed, so a trace read while a run
is still going never holds half an event. The last two take a
`TraceLevel` and keep only the events at or below it (`keeps`); engines
ask `wants` before building events that are costly to make (every
simulated state, every simulation), and emit the rest.
"""

from __future__ import annotations

from typing import Protocol, TextIO

from pugu.trace.events import Event, TraceLevel


class Tracer(Protocol):
    """Receives events; `active` is False when events would be discarded."""

    @property
    def active(self) -> bool:
        """Whether events are wanted at all."""
        ...

    def emit(self, event: Event) -> None:
        """Record one event."""
        ...


def keeps(level: TraceLevel, event: Event) -> bool:
    """Whether a trace at `level` records `event`."""
    return event.level.rank <= level.rank


def wants(tracer: Tracer, level: TraceLevel) -> bool:
    """Whether `tracer` keeps events of `level`, so that they are worth building.

    A tracer without a ``level`` attribute keeps every event it is sent.
    """
    if not tracer.active:
        return False
    kept: TraceLevel = getattr(tracer, "level", TraceLevel.ALL)
    return level.rank <= kept.rank


class NullTracer:
    """Discards events; engines skip building them."""

    @property
    def active(self) -> bool:
        """Always False."""
        return False

    def emit(self, event: Event) -> None:
        """Drop `event`."""
        del event


class ListTracer:
    """Keeps every event at or below `level` in a list, in order."""

    def __init__(self, level: TraceLevel = TraceLevel.ALL) -> None:
        self.events: list[Event] = []
        self.level = level

    @property
    def active(self) -> bool:
        """Always True."""
        return True

    def emit(self, event: Event) -> None:
        """Append `event` if the level keeps it."""
        if keeps(self.level, event):
            self.events.append(event)


class JsonlTracer:
    """Writes each event at or below `level` as one JSON line to a text stream."""

    def __init__(self, stream: TextIO, level: TraceLevel = TraceLevel.ALL) -> None:
        import json  # here: a run that writes no trace never imports it (issue 17)

        self.stream = stream
        self.level = level
        self.dumps = json.dumps

    @property
    def active(self) -> bool:
        """Always True."""
        return True

    def emit(self, event: Event) -> None:
        """Write `event` as one line (sorted keys, no NaN) and flush."""
        if not keeps(self.level, event):
            return
        line = self.dumps(event.to_json(), sort_keys=True, allow_nan=False)
        self.stream.write(line + "\n")
        self.stream.flush()
