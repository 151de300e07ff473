"""Tracers: where engines send their events.

`NullTracer` drops everything (and tells engines not to build events),
`ListTracer` keeps them for tests, and `JsonlTracer` writes one JSON object
per line, each line written whole and flushed, so a trace read while a run
is still going never holds half an event.
"""

from __future__ import annotations

import json
from typing import Protocol, TextIO

from pugu.trace.events import Event


class Tracer(Protocol):
    """Receives events; `active` is False when events would be discarded."""

    @property
    def active(self) -> bool:
        """Whether events are wanted at all."""
        ...

    def emit(self, event: Event) -> None:
        """Record one event."""
        ...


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
    """Keeps every event in a list, in order."""

    def __init__(self) -> None:
        self.events: list[Event] = []

    @property
    def active(self) -> bool:
        """Always True."""
        return True

    def emit(self, event: Event) -> None:
        """Append `event`."""
        self.events.append(event)


class JsonlTracer:
    """Writes each event as one JSON line to a text stream."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream

    @property
    def active(self) -> bool:
        """Always True."""
        return True

    def emit(self, event: Event) -> None:
        """Write `event` as one line (sorted keys, no NaN) and flush."""
        line = json.dumps(event.to_json(), sort_keys=True, allow_nan=False)
        self.stream.write(line + "\n")
        self.stream.flush()
