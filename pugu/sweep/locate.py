"""Where a key or value is written in a TOML file, for located messages.

tomllib gives values without positions, so `Locator` finds keys again in the
text, by table (``[grid]``, the n-th ``[[cases]]``) and name, line by line.
It understands the plain layout sweep files use (one ``key = value`` per
line, table headers on their own lines); when a key cannot be found (an
inline table, say) it falls back to the table's header or the file's start,
so a message is never without a place.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from dataclasses import dataclass

from pugu.lang.span import Source, Span

_HEADER = re.compile(r"^\s*(\[\[?)\s*\"?([A-Za-z0-9_\-]+)\"?\s*\]\]?\s*(#.*)?$")
_KEY = re.compile(r"^\s*(\"?)([A-Za-z0-9_\-]+)\1\s*=")


@dataclass(frozen=True, slots=True)
class Locator:
    """Finds the line and column of keys and string values in one source."""

    source: Source

    def at(self, line: int, col: int, end_col: int | None = None) -> Span:
        """The span at a 1-based line and column."""
        return Span(self.source, line, col, line, end_col or col + 1)

    def end(self) -> Span:
        """The span of the file's last line."""
        lines = self.source.text.split("\n")
        return self.at(len(lines), len(lines[-1]) + 1)

    def _tables(self) -> Iterator[tuple[int, str, tuple[str, int] | None]]:
        """Each line with its text and the table it is in (name, index)."""
        current: tuple[str, int] | None = None
        counts: dict[str, int] = {}
        for number, line in enumerate(self.source.text.split("\n"), 1):
            header = _HEADER.match(line)
            if header:
                name = header[2]
                counts[name] = counts.get(name, -1) + 1
                current = (name, counts[name])
            yield number, line, current

    def table(self, table: str, index: int = 0) -> Span:
        """The header of ``[table]`` (or the n-th ``[[table]]``)."""
        for number, line, current in self._tables():
            if current == (table, index) and _HEADER.match(line):
                return self.at(number, 1, len(line.rstrip()) + 1)
        return self.key(table)

    def key(self, key: str, table: str | None = None, index: int = 0) -> Span:
        """Where `key` is assigned in a table (None: the top level)."""
        want = (table, index) if table is not None else None
        for number, line, current in self._tables():
            found = _KEY.match(line)
            if found and found[2] == key and current == want:
                return self.at(number, found.start(1) + 1, found.end(2) + 1)
        if table is not None:
            return self.table(table, index)
        return self.at(1, 1)

    def value(self, text: str, near: Span) -> Span:
        """The string literal `text` at or after the line of `near`."""
        literal = json.dumps(text, ensure_ascii=False)
        lines = self.source.text.split("\n")
        for number in range(near.line, len(lines) + 1):
            col = lines[number - 1].find(literal)
            if col >= 0:
                return self.at(number, col + 1, col + 1 + len(literal))
        return near
