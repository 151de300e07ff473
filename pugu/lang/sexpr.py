"""S-expression values as the reader produces them, each with its source span.

`SAtom` is one token classified by kind, so later passes never re-parse
strings; `SList` is a parenthesised list. Comments ride along: ``comments``
are the whole-line comments just before a datum, ``note`` is a comment on the
same line right after it, and a list's ``closing`` comments stand before its
``)``. Spans and comments are excluded from equality, so two readings of the
same structure compare equal wherever their text came from.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from pugu.lang.span import Span
from pugu.records import record


class AtomKind(StrEnum):
    """The lexical classes of atoms."""

    NUMBER = "number"
    SYMBOL = "symbol"
    VARIABLE = "variable"  # ?x
    ATTRIBUTE = "attribute"  # ^x
    FIELD = "field"  # :x
    SPECIAL = "special"  # $MISMATCH, $parameter
    STRING = "string"  # "path/to/file.pug"


@record
class Comment:
    """One ``;`` comment, its text without the leading semicolons and space."""

    text: str
    span: Span = field(compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class SAtom:
    """One atom: its text, its kind, and (for numbers) its value."""

    text: str
    kind: AtomKind
    span: Span = field(compare=False, repr=False)
    number: float = 0.0
    comments: tuple[Comment, ...] = field(default=(), compare=False, repr=False)
    note: Comment | None = field(default=None, compare=False, repr=False)

    @property
    def name(self) -> str:
        """The text without its sigil (``?d`` -> ``d``, ``^id`` -> ``id``)."""
        if self.kind in _SIGILLED:
            return self.text[1:]
        if self.kind is AtomKind.STRING:
            return self.text[1:-1]
        return self.text


_SIGILLED = (AtomKind.VARIABLE, AtomKind.ATTRIBUTE, AtomKind.FIELD, AtomKind.SPECIAL)


@dataclass(frozen=True, slots=True)
class SList:
    """A parenthesised list of s-expressions."""

    items: tuple[SExpr, ...]
    span: Span = field(compare=False, repr=False)
    comments: tuple[Comment, ...] = field(default=(), compare=False, repr=False)
    note: Comment | None = field(default=None, compare=False, repr=False)
    closing: tuple[Comment, ...] = field(default=(), compare=False, repr=False)


SExpr = SAtom | SList


@record
class SFile:
    """A whole file: its top-level forms and the comments after the last one."""

    forms: tuple[SExpr, ...]
    span: Span = field(compare=False, repr=False)
    closing: tuple[Comment, ...] = field(default=(), compare=False, repr=False)
