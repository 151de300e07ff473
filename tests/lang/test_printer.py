"""The canonical printer: round trips, idempotence, layout, comments."""

from __future__ import annotations

import dataclasses
import string
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pugu.domains import shipped_files
from pugu.lang.build import build_document
from pugu.lang.printer import WIDTH, format_file
from pugu.lang.reader import ReaderLimits, read_file, read_text
from pugu.lang.sexpr import Comment, SExpr, SFile, SList
from pugu.lang.span import Source, Span

SHIPPED = shipped_files()

Record = tuple[tuple[int, ...], str, str]


def comment_records(sfile: SFile) -> list[Record]:
    """Every comment as (path of its datum, kind, text), in reading order."""
    records: list[Record] = []

    def walk(expr: SExpr, path: tuple[int, ...]) -> None:
        records.extend((path, "comment", c.text) for c in expr.comments)
        if isinstance(expr, SList):
            for index, item in enumerate(expr.items):
                walk(item, (*path, index))
            records.extend((path, "closing", c.text) for c in expr.closing)
        if expr.note is not None:
            records.append((path, "note", expr.note.text))

    for index, form in enumerate(sfile.forms):
        walk(form, (index,))
    records.extend(((), "closing", c.text) for c in sfile.closing)
    return records


def assert_round_trip(sfile: SFile) -> str:
    """Print `sfile`, check that the text reads back the same, return it."""
    text = format_file(sfile)
    again = read_text(text, "<printed>")
    assert again == sfile
    assert comment_records(again) == comment_records(sfile)
    assert format_file(again) == text
    assert all(line == line.rstrip() for line in text.split("\n"))
    return text


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_file_round_trips_with_its_comments(path: Path) -> None:
    sfile = read_file(path)
    assert comment_records(sfile)
    assert_round_trip(sfile)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_file_builds_the_same_after_printing(path: Path) -> None:
    sfile = read_file(path)
    again = read_text(format_file(sfile), str(path))
    assert build_document(again) == build_document(sfile)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_file_is_canonical_and_within_width(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    assert format_file(read_file(path)) == text
    assert max(len(line) for line in text.splitlines()) <= WIDTH


MESSY = """\
; The header of the file.

;; A second paragraph of the header.
(parameters (gain   2.50)   ; a note on gain
  (margin 0.1)
  ; closing comment of the section
  )
(concepts ((robot-facing ^id (?r ?o) ^angle ?a) :elements ((robot ^id ?r)
  (object ^id ?o ^angle ?a)) :veracity (- 1.0 (/ (abs ?a) 180.0)))
 ((robot-at ^id (?r ?o) ^distance ?d)
   ; the matched entities
   :elements ((robot ^id ?r ^radius ?rr) (object ^id ?o ^distance ?d ^radius ?or))
   :binds ((?b (- ?d (+ ?rr ?or)))) :veracity (cond ((> ?b 10.0) 0.0)
   ((= ?b 0.0) 1.0) (t (/ (- 10.0 ?b)
   10.0)))))
; The end.
"""

CANONICAL = """\
; The header of the file.

; A second paragraph of the header.
(parameters
  (gain 2.50)  ; a note on gain
  (margin 0.1)
  ; closing comment of the section
)

(concepts
  ((robot-facing ^id (?r ?o) ^angle ?a)
   :elements ((robot ^id ?r) (object ^id ?o ^angle ?a))
   :veracity (- 1.0 (/ (abs ?a) 180.0)))
  ((robot-at ^id (?r ?o) ^distance ?d)
   ; the matched entities
   :elements ((robot ^id ?r ^radius ?rr) (object ^id ?o ^distance ?d ^radius ?or))
   :binds ((?b (- ?d (+ ?rr ?or))))
   :veracity (cond ((> ?b 10.0) 0.0)
                   ((= ?b 0.0) 1.0)
                   (t (/ (- 10.0 ?b) 10.0)))))
; The end.
"""


def test_messy_file_prints_in_canonical_layout() -> None:
    sfile = read_text(MESSY)
    assert format_file(sfile) == CANONICAL
    assert_round_trip(sfile)
    assert build_document(read_text(CANONICAL)) == build_document(sfile)


LONG_PERCEPTS = """\
(scenario s :knowledge ("k.pug") :percepts ((object ^id O1 ^type obstacle
^distance 2.0155644 ^angle -7.1250163 ^radius 0.4 ^colour red ^weight 12.5)))
"""

LONG_PERCEPTS_CANONICAL = """\
(scenario s
  :knowledge ("k.pug")
  :percepts ((object ^id O1 ^type obstacle ^distance 2.0155644 ^angle -7.1250163
                     ^radius 0.4 ^colour red ^weight 12.5)))
"""


def test_long_pattern_fills_its_pairs_under_the_first() -> None:
    assert format_file(read_text(LONG_PERCEPTS)) == LONG_PERCEPTS_CANONICAL


COMMENTS_EVERYWHERE = """\
(
 ; before the head
 concepts  ; on the head
 ((
   p ^id ?x) :veracity  ; on the keyword
  ; before the value
  1.0)
 (  ; opening the list
  ; only the closing comment
 )
 ((q ^id ?y)
  :veracity (cond ((> ?y 1) 0.0) ; on a clause
                  (t 1.0)))  ; on the rule
)  ; on the section
;
;  indented text
"""


def test_comments_in_every_position_survive() -> None:
    text = assert_round_trip(read_text(COMMENTS_EVERYWHERE))
    assert "concepts  ; on the head\n" in text
    assert text.endswith("\n;\n;  indented text\n")


def test_empty_file_prints_as_empty_text() -> None:
    assert format_file(read_text("")) == ""
    assert format_file(read_text("; only\n; comments")) == "; only\n; comments\n"


def test_number_spelling_is_kept() -> None:
    text = format_file(read_text("(parameters (a 2.50) (b 1e3) (c .5) (d +7))"))
    assert text == "(parameters\n  (a 2.50)\n  (b 1e3)\n  (c .5)\n  (d +7))\n"


def test_nesting_at_the_reader_limit_prints() -> None:
    depth = ReaderLimits().max_depth
    sfile = read_text("(f " * depth + "x" + ")" * depth)
    text = format_file(sfile)
    assert "".join(text.split()) == "".join(("(f " * depth + "x" + ")" * depth).split())
    assert read_text(text).forms == sfile.forms


# Random trees: atoms of every kind and comments in every position.

_SPAN = Span(Source("<generated>", ""), 1, 1, 1, 1)
_NAME = st.from_regex(r"[A-Za-z_*/<>=!%&][A-Za-z0-9_*+\-/<>=!%&.]{0,7}", fullmatch=True)
_ATOM_TEXT = st.one_of(
    _NAME,
    st.sampled_from(["+", "-", "-x", "t", "*dd", "<="]),
    st.builds("?{}".format, _NAME),
    st.builds("^{}".format, _NAME),
    st.builds(":{}".format, _NAME),
    st.builds("${}".format, _NAME),
    st.from_regex(
        r"[+-]?([0-9]{1,5}(\.[0-9]{0,3})?|\.[0-9]{1,3})([eE][+-]?[0-9]{1,2})?",
        fullmatch=True,
    ),
    st.builds('"{}"'.format, st.text(string.ascii_letters + " ;()'", max_size=12)),
)
_TEXT = st.text(string.printable.replace("\n", "").replace("\r", ""), max_size=20).map(
    str.rstrip
)
_COMMENTS = st.lists(_TEXT, max_size=2).map(
    lambda texts: tuple(Comment(text, _SPAN) for text in texts)
)
_NOTE = st.none() | _TEXT.map(lambda text: Comment(text, _SPAN))


def _atom(text: str, comments: tuple[Comment, ...], note: Comment | None) -> SExpr:
    atom = read_text(text).forms[0]
    return dataclasses.replace(atom, comments=comments, note=note)


def _list(
    items: list[SExpr],
    comments: tuple[Comment, ...],
    note: Comment | None,
    closing: tuple[Comment, ...],
) -> SExpr:
    return SList(tuple(items), _SPAN, comments, note, closing)


_ATOMS = st.builds(_atom, _ATOM_TEXT, _COMMENTS, _NOTE)
_TREES = st.recursive(
    _ATOMS,
    lambda children: st.builds(
        _list, st.lists(children, max_size=6), _COMMENTS, _NOTE, _COMMENTS
    ),
    max_leaves=40,
)
_FILES = st.builds(
    lambda forms, closing: SFile(tuple(forms), _SPAN, closing),
    st.lists(_TREES, max_size=4),
    _COMMENTS,
)


@settings(max_examples=200, deadline=None)
@given(_FILES)
def test_random_trees_round_trip_and_print_idempotently(sfile: SFile) -> None:
    assert_round_trip(sfile)
