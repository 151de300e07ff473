"""JSON data files from anyone: numbers and strings within bounds, or an error.

Traces, saved plans and results databases travel between labs, so pugu
reads them as a stranger's files. Python's `json` decodes an integer of any
size (one too large for a float overflows later, one of more than 4,300
digits raises ``ValueError`` as it is decoded), accepts ``NaN`` and
``Infinity``, and turns ``1e999`` into an infinity. `loads` refuses each of
these with a `DataError` that says what it found and where: integers must
fit in 64 bits (`MAX_INT`, what SQLite stores), every number must be
finite, and no string may be longer than `MAX_TEXT` characters. What a
value means (which fields, which kinds) is the caller's schema to check.
"""

from __future__ import annotations

import json
import os
from typing import Any

MAX_INT = 2**63 - 1
"""The largest integer a data file may hold (in magnitude): a signed 64-bit one."""

MAX_TEXT = 1_000_000
"""The most characters in one string of a data file."""

MAX_NAME = 255
"""The most characters in a file name recorded in a data file (a common
file-system limit on one path component)."""

_MAX_DIGITS = len(str(MAX_INT))


class DataError(ValueError):
    """A value out of bounds: `message` says what, `line` and `column` where."""

    def __init__(self, message: str, line: int, column: int) -> None:
        super().__init__(f"{line}:{column}: {message}")
        self.message = message
        self.line = line
        self.column = column


def loads(text: str) -> Any:
    """Decode `text` as JSON with every number and string within bounds.

    Raises `json.JSONDecodeError` for text that is not JSON and `DataError`
    for a value out of bounds (both are ``ValueError``). The hooks cost
    about a fifth more than `json.loads` on a trace's number-heavy lines.
    """
    found: list[tuple[str, str]] = []  # (the offending literal, what is wrong)

    def integer(literal: str) -> int:
        digits = literal.lstrip("-")
        if len(digits) >= _MAX_DIGITS and (
            len(digits) > _MAX_DIGITS or int(digits) > MAX_INT
        ):
            found.append((literal[:40], f"an integer of {len(digits)} digits"))
            raise _Refused
        return int(literal)

    def number(literal: str) -> float:
        value = float(literal)
        if value - value != 0.0:  # inf - inf is nan; faster than isfinite
            found.append((literal[:40], f"{literal[:40]}, not a finite number"))
            raise _Refused
        return value

    def constant(literal: str) -> float:
        found.append((literal, f"{literal}, not a finite number"))
        raise _Refused

    decoder = json.JSONDecoder(
        parse_int=integer, parse_float=number, parse_constant=constant
    )
    try:
        data = decoder.decode(text)
    except RecursionError:  # arrays or objects nested thousands deep
        raise DataError(
            "values nested too deeply: expected the few levels pugu writes", 1, 1
        ) from None
    except _Refused:
        literal, what = found[-1]
        line, column = _where(text, literal)
        bound = "a finite number" if "finite" in what else f"at most {MAX_INT}"
        raise DataError(f"found {what}: expected {bound}", line, column) from None
    long = _long_string(data) if len(text) > MAX_TEXT else None
    if long is not None:
        line, column = _where(text, json.dumps(long[:40])[:-1])
        raise DataError(
            f"found a string of {len(long)} characters: expected at most {MAX_TEXT}",
            line,
            column,
        )
    return data


class _Refused(Exception):
    """Raised inside the decoder's hooks to stop it at a bad number."""


def _long_string(data: object) -> str | None:
    """The first string (or object key) in `data` longer than `MAX_TEXT`."""
    stack = [data]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            if len(item) > MAX_TEXT:
                return item
        elif isinstance(item, dict):
            stack.extend(item.keys())
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
    return None


def _where(text: str, literal: str) -> tuple[int, int]:
    """The 1-based line and column of `literal` in `text` (1:1 if not found)."""
    index = max(text.find(literal), 0)
    line = text.count("\n", 0, index) + 1
    return line, index - (text.rfind("\n", 0, index) + 1) + 1


def is_file_name(text: str) -> bool:
    r"""Whether `text` is one path component: no folder, not ``.`` or ``..``.

    It must also be a name the file system can hold: a lone surrogate that
    no undecodable byte stands for (``\ud800``) is not.
    """
    return (
        0 < len(text) <= MAX_NAME
        and text not in (".", "..")
        and not any(c in text for c in "/\\\0")
        and _encodable(text)
    )


def _encodable(name: str) -> bool:
    """Whether `name` encodes as a file name (`os.fsencode`)."""
    try:
        os.fsencode(name)
    except UnicodeError:
        return False
    return True
