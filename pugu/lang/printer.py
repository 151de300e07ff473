"""The canonical printer: an s-expression file, comments and all, to .pug text.

`format_file` prints an `SFile` as the reader produced it. It normalises the
layout (indentation, line breaks, spaces, blank lines, where comments go) and
never the spelling of an atom, so ``2.50`` stays ``2.50``. Reading the output
gives the same tree with the same comments on the same data, and printing it
again gives the same text.

Layout rules, in the order they are tried for a list at column ``c``:

1. A list with no comment inside it that fits within `WIDTH` columns (counting
   the ``)`` that follow it) prints on one line. Three shapes always break, as
   in the paper's tables: a top-level form ``(SECTION ITEM ...)``, a rule
   ``(HEAD :field VALUE ...)`` and a ``cond`` of three or more clauses.
2. A ``:field VALUE`` or ``^attr VALUE`` pair stays on one line, the value
   starting after the keyword and breaking further if it must.
3. A broken list is laid out by its first item:

   - a top-level form (symbol first): the symbol and any plain atoms after it
     (``scenario delivery``) on the first line, then one item or pair per line
     at ``c + 2``;
   - a list or a keyword first (a rule, a list of patterns, binds, a ``cond``
     clause): one item or pair per line, aligned at ``c + 1``;
   - a symbol, ``?var`` or ``$special`` first (a call, a pattern, an update):
     the symbol and the first argument on the first line, the rest aligned
     under the first argument; when every argument is an atom or a pair (a
     pattern), as many as fit go on each line, otherwise one per line. When an
     argument would fit at ``c + 2`` but not under the first argument, the
     arguments go at ``c + 2`` instead;
   - a number or string first (data): as many items as fit on each line, at
     ``c + 1``.

4. Whole-line comments print on their own lines, at the column of the datum
   they precede. A same-line note follows its datum after two spaces, and
   whatever comes next starts a new line. A list's closing comments print on
   their own lines at the column of its items, and its ``)`` then goes on a
   line of its own under its ``(``; so does the ``)`` after an item with a
   note. Notes do not count toward the width.
5. Top-level forms are separated by one blank line. Among a top-level form's
   leading comments, and between the last form and the file's closing
   comments, a blank line is kept where the source had one or more (so a
   file's header stays apart from its first form). The text ends with one
   newline; an empty file prints as the empty string.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeGuard

from pugu.errors import PugResourceError
from pugu.lang.sexpr import AtomKind, Comment, SAtom, SExpr, SFile, SList

WIDTH = 88
"""The line width the printer keeps within, where the atoms allow."""

_KEYS = (AtomKind.FIELD, AtomKind.ATTRIBUTE)
_DATA = (AtomKind.NUMBER, AtomKind.STRING)

Lines = list[str]
"""Printed lines: the first one relative to its start column, the rest whole."""

Unit = tuple[SExpr, ...]
"""Items kept together on one line: a single item, or a keyword and its value."""


def format_file(sfile: SFile) -> str:
    """The canonical text of `sfile`, ending with one newline.

    Raises:
        PugResourceError: the lists nest too deeply to print.
    """
    try:
        return _Printer().file(sfile)
    except RecursionError:
        raise PugResourceError("lists nested too deeply to print", sfile.span) from None


def comment_line(comment: Comment) -> str:
    """A comment as printed: ``; text`` (the reader gives back `text`)."""
    return f"; {comment.text}".rstrip()


@dataclass(frozen=True, slots=True)
class _Layout:
    """How a broken list places its units.

    `lead` units go on the opening line, the others on lines starting at
    column `indent`, packed as many to a line as fit when `fill`, else one
    per line.
    """

    lead: int
    indent: int
    fill: bool


class _Printer:
    """One printing of one file, caching the one-line text of each list."""

    def __init__(self) -> None:
        self._flat: dict[int, str | None] = {}

    def file(self, sfile: SFile) -> str:
        """The text of a whole file."""
        lines: Lines = []
        previous: SExpr | None = None
        for form in sfile.forms:
            if previous is not None:
                lines.append("")
            lines.extend(_paragraphs(form.comments, form.span.line))
            lines.extend(self.render(form, 0, 0, top=True))
            previous = form
        if sfile.closing:
            if previous is not None:
                gap = sfile.closing[0].span.line - previous.span.end_line
                lines.extend([""] * (gap > 1))
            lines.extend(_paragraphs(sfile.closing, None))
        return "".join(line + "\n" for line in lines)

    def flat(self, expr: SExpr) -> str | None:
        """The one-line text of `expr`, or None when a comment inside it breaks it.

        Only comments inside the datum count; its own leading comments and
        note are printed around it by the caller.
        """
        if isinstance(expr, SAtom):
            return expr.text
        if id(expr) not in self._flat:
            self._fill_flat(expr)
        return self._flat[id(expr)]

    def _fill_flat(self, root: SList) -> None:
        """Cache the one-line text of `root` and its lists, deepest first.

        An explicit stack keeps deep nesting off the Python stack.
        """
        stack: list[tuple[SList, bool]] = [(root, False)]
        while stack:
            node, ready = stack.pop()
            if ready:
                self._flat[id(node)] = self._join(node)
            elif id(node) not in self._flat:
                stack.append((node, True))
                stack.extend(
                    (item, False) for item in node.items if isinstance(item, SList)
                )

    def _join(self, expr: SList) -> str | None:
        if expr.closing:
            return None
        parts: list[str] = []
        for item in expr.items:
            text = self.flat(item)
            if text is None or item.comments or item.note is not None:
                return None
            parts.append(text)
        return "(" + " ".join(parts) + ")"

    def unit_flat(self, unit: Unit) -> str | None:
        """The one-line text of a unit, or None when it cannot be one line."""
        if len(unit) == 2 and (unit[0].note is not None or unit[1].comments):
            return None
        parts: list[str] = []
        for item in unit:
            text = self.flat(item)
            if text is None:
                return None
            parts.append(text)
        return " ".join(parts)

    def render(self, expr: SExpr, col: int, tail: int, top: bool = False) -> Lines:
        """`expr` printed from column `col` with `tail` characters after it.

        The lines include the datum's note but not its leading comments.
        """
        if isinstance(expr, SAtom):
            lines = [expr.text]
        else:
            text = self.flat(expr)
            if (
                text is not None
                and col + len(text) + tail <= WIDTH
                and not _always_broken(expr, top)
            ):
                lines = [text]
            else:
                lines = self.broken(expr, col, tail, top)
        if expr.note is not None:
            lines[-1] += "  " + comment_line(expr.note)
        return lines

    def broken(self, expr: SList, col: int, tail: int, top: bool) -> Lines:
        """`expr` over several lines (or one, if its units all lead)."""
        units = _units(expr.items)
        layout = self.layout(units, col, tail, top)
        inline = not expr.closing and not (units and units[-1][-1].note is not None)
        lines = ["("]
        cur = col + 1  # the column after the text of the last line
        breaks = False  # the next unit must start a new line
        for k, unit in enumerate(units):
            unit_tail = tail + 1 if inline and k == len(units) - 1 else 0
            same = self.same_line(unit, k, layout, breaks, cur + 1 + unit_tail)
            at = cur + (k > 0) if same else (col + 1 if k == 0 else layout.indent)
            if len(unit) == 1:  # saves a stack frame per level of nesting
                printed = self.render(unit[0], at, unit_tail)
            else:
                printed = self.pair(unit, at, unit_tail)
            if same:
                lines[-1] += " " * (k > 0) + printed[0]
            else:
                lines.extend(_comment_lines(unit[0].comments, at))
                lines.append(" " * at + printed[0])
            lines.extend(printed[1:])
            cur = at + len(printed[0]) if len(printed) == 1 else len(printed[-1])
            breaks = unit[-1].note is not None or (len(printed) > 1 and layout.fill)
        if inline:
            lines[-1] += ")"
        else:
            lines.extend(_comment_lines(expr.closing, layout.indent))
            lines.append(" " * col + ")")
        return lines

    def same_line(
        self, unit: Unit, k: int, layout: _Layout, breaks: bool, need: int
    ) -> bool:
        """Whether the `k`-th unit goes on the current line.

        `need` is the column the unit would end at if it were empty.
        """
        if unit[0].comments:
            return False
        if k == 0:
            return True
        if breaks:
            return False
        if k < layout.lead:
            return True
        text = self.unit_flat(unit) if layout.fill else None
        return text is not None and need + len(text) <= WIDTH

    def pair(self, unit: Unit, col: int, tail: int) -> Lines:
        """A keyword and its value from column `col`, without leading comments."""
        key, value = unit
        assert isinstance(key, SAtom)
        if key.note is None and not value.comments:
            printed = self.render(value, col + len(key.text) + 1, tail)
            return [f"{key.text} {printed[0]}", *printed[1:]]
        at = col + 2
        printed = self.render(value, at, tail)
        return [
            *self.render(key, col, 0),
            *_comment_lines(value.comments, at),
            " " * at + printed[0],
            *printed[1:],
        ]

    def layout(self, units: Sequence[Unit], col: int, tail: int, top: bool) -> _Layout:
        """The layout of a broken list, chosen by its first item (rule 3)."""
        if not units:
            return _Layout(0, col + 1, False)
        head = units[0][0]
        if isinstance(head, SList) or head.kind in _KEYS:
            return _Layout(1, col + 1, False)
        if head.kind in _DATA:
            return _Layout(1, col + 1, True)
        if top and head.kind is AtomKind.SYMBOL:
            lead = 1
            while lead < len(units) and _is_plain(units[lead]):
                lead += 1
            return _Layout(lead, col + 2, False)
        fill = all(len(unit) == 2 or _is_plain(unit) for unit in units[1:])
        align = col + len(head.text) + 2
        for k, unit in enumerate(units[1:], 1):
            text = self.unit_flat(unit)
            if text is None:
                continue
            need = len(text) + (tail + 1 if k == len(units) - 1 else 0)
            if align + need > WIDTH >= col + 2 + need:
                return _Layout(1, col + 2, fill)
        return _Layout(2, align, fill)


def _always_broken(expr: SList, top: bool) -> bool:
    """A section, a rule or a long ``cond`` breaks even when it would fit."""
    items = expr.items
    if top:
        return len(items) > 1 and _is_symbol(items[0])
    if len(items) > 3 and _is_symbol(items[0]) and items[0].text == "cond":
        return True
    return (
        len(items) > 1
        and isinstance(items[0], SList)
        and isinstance(items[1], SAtom)
        and items[1].kind is AtomKind.FIELD
    )


def _units(items: Sequence[SExpr]) -> list[Unit]:
    """`items` grouped into units: each keyword with the value after it."""
    units: list[Unit] = []
    index = 0
    while index < len(items):
        item = items[index]
        if _is_key(item) and index + 1 < len(items) and not _is_key(items[index + 1]):
            units.append((item, items[index + 1]))
            index += 2
        else:
            units.append((item,))
            index += 1
    return units


def _is_key(expr: SExpr) -> bool:
    return isinstance(expr, SAtom) and expr.kind in _KEYS


def _is_symbol(expr: SExpr) -> TypeGuard[SAtom]:
    return isinstance(expr, SAtom) and expr.kind is AtomKind.SYMBOL


def _is_plain(unit: Unit) -> bool:
    """A unit of one atom that is not a keyword."""
    return len(unit) == 1 and isinstance(unit[0], SAtom) and not _is_key(unit[0])


def _comment_lines(comments: Sequence[Comment], col: int) -> Lines:
    return [" " * col + comment_line(comment) for comment in comments]


def _paragraphs(comments: Sequence[Comment], before: int | None) -> Lines:
    """Top-level comments, keeping one blank line where the source had any.

    `before` is the line of the form they precede (None at the end of file).
    """
    lines: Lines = []
    for index, comment in enumerate(comments):
        lines.append(comment_line(comment))
        following = (
            comments[index + 1].span.line if index + 1 < len(comments) else before
        )
        if following is not None and following - comment.span.line > 1:
            lines.append("")
    return lines
