"""The reader: text to s-expressions with a source span on every atom and list.

A regular-expression tokenizer runs over the whole text; an explicit stack
(not recursion) builds the lists, so nesting depth is bounded by a documented
limit and never by Python's stack. Limits (see `ReaderLimits`): 10 MB of text,
200 levels of nesting (later passes walk the tree recursively, and no real
knowledge file comes near it), number literals of at most 64 characters.
Numbers must be finite and written with ASCII digits.
"""

from __future__ import annotations

import math
import re
from pathlib import Path

from pugu.errors import PugResourceError, PugSyntaxError
from pugu.inputs import InputTooLarge, decode_text, read_input
from pugu.lang.sexpr import AtomKind, Comment, SAtom, SExpr, SFile, SList
from pugu.lang.span import Source, Span, quoted
from pugu.records import record

MAX_NUMBER_LENGTH = 64
"""The most characters in a number literal."""


@record
class ReaderLimits:
    """Bounds checked before any deep work on a text."""

    max_bytes: int = 10_000_000
    max_depth: int = 200
    max_number_length: int = MAX_NUMBER_LENGTH
    any_knowledge: bool = False
    """Whether a knowledge file may be any regular file, not only a ``.pug``."""


_TOKEN = re.compile(
    r"""(?P<ws>[ \t\r\f\v]+)|(?P<nl>\n)|(?P<comment>;[^\n]*)|(?P<open>\()|(?P<close>\))
    |(?P<string>"[^"\n]*")|(?P<badstring>"[^"\n]*)|(?P<atom>[^\s();"]+)""",
    re.VERBOSE,
)
_NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_LOOKS_NUMERIC = re.compile(r"[+-]?\.?[0-9]")
_NAME = re.compile(r"[A-Za-z_*+\-/<>=!%&][A-Za-z0-9_*+\-/<>=!%&.]*")
_SIGILS = {
    "?": AtomKind.VARIABLE,
    "^": AtomKind.ATTRIBUTE,
    ":": AtomKind.FIELD,
    "$": AtomKind.SPECIAL,
}


class _Frame:
    """A list being read: its opening span, items so far, pending comments.

    A plain class with slots: one is made for every ``(`` read.
    """

    __slots__ = ("items", "open_span", "pending")

    def __init__(self, open_span: Span) -> None:
        self.open_span = open_span
        self.items: list[SExpr] = []
        self.pending: list[Comment] = []


def _likely_place(items: list[SExpr]) -> str:
    """Where a ``)`` is likely missing inside an unclosed list, as a clause.

    An unclosed section is often one whose last rule took the ``)`` a rule
    above lacks: that rule holds a list that starts a later line at or left
    of its own column, as its next sibling would. The first such list, in
    reading order, is named; none, the empty string.
    """
    stack = [item for item in reversed(items) if isinstance(item, SList)]
    while stack:
        form = stack.pop()
        for item in form.items:
            span = item.span
            later = span.line > form.span.line and span.col <= form.span.col
            if isinstance(item, SList) and later:
                return (
                    f" (likely the list at {form.span.line}:{form.span.col} "
                    f"lacks its ) before {span.line}:{span.col})"
                )
        stack.extend(item for item in reversed(form.items) if isinstance(item, SList))
    return ""


def read_file(path: Path | str, limits: ReaderLimits | None = None) -> SFile:
    """Read the regular file at `path`, at most ``max-file-bytes`` of it.

    The file goes through `pugu.inputs`: a device, a FIFO or a folder is
    refused before it is opened (exit 2), and no more than the limit plus
    one byte is ever read (exit 3 past it), whatever size the file reports.
    A UTF-8 byte-order mark at the start is dropped.
    """
    limits = limits or ReaderLimits()
    file = Path(path)
    try:
        data = read_input(file, limits.max_bytes, "file", "max-file-bytes")
    except InputTooLarge as exc:
        size = (
            f"{exc.size} bytes" if exc.size else f"more than {limits.max_bytes} bytes"
        )
        raise PugResourceError(
            f"file of {size} is too big: expected at most {limits.max_bytes} "
            "bytes (setting max-file-bytes)",
            _first_line(file, exc.head),
        ) from None
    return read(Source(str(file), decode_text(data, file)), limits)


def _first_line(file: Path, head: bytes) -> Span:
    """A span on the first line of a file too big to read, for the excerpt."""
    line = head.decode("utf-8", "replace").removeprefix("\ufeff").split("\n")[0]
    return Span(Source(str(file), line), 1, 1, 1, 2)


def read_text(text: str, name: str = "<string>") -> SFile:
    """Read `text`, naming it `name` in messages."""
    return read(Source(name, text))


def read(source: Source, limits: ReaderLimits | None = None) -> SFile:
    """Read every top-level form of `source`."""
    limits = limits or ReaderLimits()
    if len(source.text.encode("utf-8", "surrogatepass")) > limits.max_bytes:
        raise PugResourceError(
            f"text is too big: expected at most {limits.max_bytes} bytes (setting "
            "max-file-bytes)",
            Span(source, 1, 1, 1, 2),
        )
    return _Reader(source, limits).run()


class _Reader:
    """One pass over the tokens of a source, building lists on a stack."""

    def __init__(self, source: Source, limits: ReaderLimits) -> None:
        self.source = source
        self.limits = limits
        self.line = 1
        self.line_start = 0
        self.top = _Frame(Span(source, 1, 1, 1, 1))
        self.stack: list[_Frame] = [self.top]
        self.last: tuple[SExpr, int] | None = None  # last datum and its end line

    def span(self, start: int, end: int) -> Span:
        col = start - self.line_start + 1
        return Span(self.source, self.line, col, self.line, col + (end - start))

    def run(self) -> SFile:
        for match in _TOKEN.finditer(self.source.text):
            kind = match.lastgroup
            if kind == "ws":  # a third of the tokens: skipped before any call
                continue
            if kind == "nl":
                self.line += 1
                self.line_start = match.end()
                continue
            self.token(match, kind)
        if len(self.stack) > 1:
            frame = self.stack[-1]
            raise PugSyntaxError(
                "unclosed list: expected a ) to match this ("
                + _likely_place(frame.items),
                frame.open_span,
            )
        end = Span(self.source, self.line, 1, self.line, 1)
        return SFile(
            tuple(self.top.items), self.top.open_span.to(end), tuple(self.top.pending)
        )

    def token(self, match: re.Match[str], kind: str | None) -> None:
        """One token other than whitespace and newlines, the commonest first."""
        start, end = match.span()
        if kind == "atom" or kind == "string":
            self.add(self.atom(match.group(), self.span(start, end), kind))
        elif kind == "open":
            self.open(self.span(start, end))
        elif kind == "close":
            self.close(self.span(start, end))
        elif kind == "comment":
            self.comment(match.group(), self.span(start, end))
        elif kind == "badstring":
            raise PugSyntaxError(
                'unterminated string: expected a closing " on the same line',
                self.span(start, end),
            )

    def comment(self, text: str, span: Span) -> None:
        comment = Comment(text.lstrip(";").removeprefix(" ").rstrip(), span)
        if self.last is not None and self.last[1] == self.line:
            datum = self.last[0]
            parent = self.stack[-1].items
            if parent and parent[-1] is datum and datum.note is None:
                parent[-1] = _with_note(datum, comment)
                self.last = None
                return
        self.stack[-1].pending.append(comment)

    def open(self, span: Span) -> None:
        if len(self.stack) > self.limits.max_depth:
            raise PugResourceError(
                f"lists nested too deeply: expected at most {self.limits.max_depth} "
                "levels (setting max-depth)",
                span,
            )
        self.stack.append(_Frame(span))
        self.last = None

    def close(self, span: Span) -> None:
        if len(self.stack) == 1:
            raise PugSyntaxError(
                "unexpected ): expected no ) where no list is open", span
            )
        frame = self.stack.pop()
        parent = self.stack[-1]
        slist = SList(
            tuple(frame.items),
            frame.open_span.to(span),
            tuple(parent.pending),
            None,
            tuple(frame.pending),
        )
        parent.pending.clear()
        parent.items.append(slist)
        self.last = (slist, self.line)

    def add(self, atom: SAtom) -> None:
        frame = self.stack[-1]
        if frame.pending:
            atom = _with_comments(atom, tuple(frame.pending))
            frame.pending.clear()
        frame.items.append(atom)
        self.last = (atom, self.line)

    def atom(self, text: str, span: Span, kind: str | None) -> SAtom:
        if kind == "string":
            return SAtom(text, AtomKind.STRING, span)
        if _LOOKS_NUMERIC.match(text):
            return SAtom(text, AtomKind.NUMBER, span, self.number(text, span))
        sigil = _SIGILS.get(text[0])
        name = text[1:] if sigil else text
        if not _NAME.fullmatch(name):
            what = f"a name after {text[0]!r}" if sigil else "a symbol or number"
            raise PugSyntaxError(
                f"malformed atom {quoted(text)}: expected {what}", span
            )
        return SAtom(text, sigil or AtomKind.SYMBOL, span)

    def number(self, text: str, span: Span) -> float:
        try:
            return number_value(text, self.limits.max_number_length)
        except BadNumber as error:
            raise PugSyntaxError(str(error), span) from None


class BadNumber(ValueError):
    """A text that is not a number of the language: why, and what was expected."""

    def __init__(self, message: str, expected: str) -> None:
        super().__init__(f"{message}: expected {expected}")
        self.expected = expected


NUMBER_FORM = "digits with an optional point and exponent, such as 2.5 or -1e-3"


def number_value(text: str, max_length: int = MAX_NUMBER_LENGTH) -> float:
    """The value of `text` written as the language writes numbers.

    The one number grammar of pugu: the knowledge language, ``--set``,
    ``--noise`` and sweep values all read numbers with it. ASCII digits with
    an optional sign, point and exponent (``2.5``, ``-1e-3``, ``5.``,
    ``.5``), at most `max_length` characters, finite: no ``1_0``, no
    full-width or other non-ASCII digits, no ``nan``, ``inf`` or ``0x10``
    (which Python's `float` would take), no surrounding space.
    """
    if len(text) > max_length:
        raise BadNumber(
            f"number literal of {len(text)} characters",
            f"at most {max_length}",
        )
    if text.lower().lstrip("+-") in ("nan", "inf", "infinity"):
        raise BadNumber(f"{quoted(text)} is not a finite number", "a finite number")
    if not _NUMBER.fullmatch(text):
        raise BadNumber(f"malformed number {quoted(text)}", NUMBER_FORM)
    value = float(text)
    if not math.isfinite(value):
        raise BadNumber(f"number {text} is not finite", "a finite number")
    return value


def _with_note(datum: SExpr, note: Comment) -> SExpr:
    if isinstance(datum, SAtom):
        return SAtom(
            datum.text, datum.kind, datum.span, datum.number, datum.comments, note
        )
    return SList(datum.items, datum.span, datum.comments, note, datum.closing)


def _with_comments(atom: SAtom, comments: tuple[Comment, ...]) -> SAtom:
    return SAtom(atom.text, atom.kind, atom.span, atom.number, comments, atom.note)
