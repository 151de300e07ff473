from __future__ import annotations

import pytest

from pugu.errors import PugResourceError, PugSyntaxError
from pugu.lang.reader import ReaderLimits, read, read_text
from pugu.lang.sexpr import AtomKind, SAtom, SList
from pugu.lang.span import Source


@pytest.mark.parametrize(
    ("text", "kind"),
    [
        ("12", AtomKind.NUMBER),
        ("-0.5", AtomKind.NUMBER),
        ("1e-3", AtomKind.NUMBER),
        (".25", AtomKind.NUMBER),
        ("robot-at", AtomKind.SYMBOL),
        ("*dd", AtomKind.SYMBOL),
        ("<=", AtomKind.SYMBOL),
        ("-", AtomKind.SYMBOL),
        ("?r", AtomKind.VARIABLE),
        ("^id", AtomKind.ATTRIBUTE),
        (":elements", AtomKind.FIELD),
        ("$MISMATCH", AtomKind.SPECIAL),
        ('"rover.pug"', AtomKind.STRING),
    ],
)
def test_atoms_are_classified_by_kind(text: str, kind: AtomKind) -> None:
    (atom,) = read_text(text).forms
    assert isinstance(atom, SAtom)
    assert atom.kind is kind


def test_numbers_carry_their_value() -> None:
    (atom,) = read_text("-2.5e1").forms
    assert isinstance(atom, SAtom) and atom.number == -25.0


def test_every_atom_and_list_has_a_span() -> None:
    (form,) = read_text("(a\n  (b ?c))", "f.pug").forms
    assert isinstance(form, SList)
    inner = form.items[1]
    assert isinstance(inner, SList)
    assert (form.span.line, form.span.col, form.span.end_line) == (1, 1, 2)
    assert (inner.span.line, inner.span.col, inner.span.end_col) == (2, 3, 9)
    var = inner.items[1]
    assert (var.span.file, var.span.line, var.span.col) == ("f.pug", 2, 6)


def test_comments_attach_to_the_nearest_form() -> None:
    text = "; about a\n(a 1 ; one\n ; before b\n b\n ; closing\n)\n; end\n"
    sfile = read_text(text)
    (form,) = sfile.forms
    assert isinstance(form, SList)
    assert [c.text for c in form.comments] == ["about a"]
    assert form.items[1].note is not None and form.items[1].note.text == "one"
    assert [c.text for c in form.items[2].comments] == ["before b"]
    assert [c.text for c in form.closing] == ["closing"]
    assert [c.text for c in sfile.closing] == ["end"]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("(a (b)", "unclosed list"),
        ("(a))", "unexpected )"),
        ("1e999", "not finite"),
        ("1" * 70, "number literal of 70 characters"),
        ("12abc", "malformed number"),
        ("?", "malformed atom"),
        ('"open', "unterminated string"),
    ],
)
def test_bad_text_gives_a_located_syntax_error(text: str, message: str) -> None:
    with pytest.raises(PugSyntaxError) as caught:
        read_text(text, "bad.pug")
    assert message in caught.value.message
    assert caught.value.span is not None
    assert caught.value.render().startswith("bad.pug:1:")


def test_nesting_past_the_limit_is_a_resource_error() -> None:
    limits = ReaderLimits(max_depth=10)
    read(Source("ok.pug", "(" * 10 + ")" * 10), limits)
    with pytest.raises(PugResourceError, match="nested too deeply"):
        read(Source("deep.pug", "(" * 11 + ")" * 11), limits)


def test_deep_nesting_never_reaches_python_recursion() -> None:
    with pytest.raises(PugResourceError):
        read_text("(" * 100_000)


def test_nesting_at_the_limit_builds_and_compares() -> None:
    from pugu.lang.build import build_document

    depth = ReaderLimits().max_depth
    text = "(concepts ((c ^id ?x) :veracity " + "(+ 1 " * (depth - 4) + "1"
    text += ")" * (depth - 4) + "))"
    one, two = read_text(text), read_text(text)
    assert one == two
    assert build_document(one) == build_document(two)


def test_only_ascii_digits_make_numbers() -> None:
    with pytest.raises(PugSyntaxError):
        read_text("\u0663")  # ARABIC-INDIC DIGIT THREE is no number here


def test_excerpt_line_counts_only_newlines() -> None:
    with pytest.raises(PugSyntaxError) as caught:
        read_text("(a)\f\n(b\n", "ff.pug")
    assert "(b" in caught.value.render()


def test_text_past_the_size_limit_is_a_resource_error() -> None:
    with pytest.raises(PugResourceError, match="too big"):
        read(Source("big.pug", "a " * 60), ReaderLimits(max_bytes=100))


def test_reading_is_structural_equality_independent_of_layout() -> None:
    one = read_text("(a ^b 1.0 (c ?d))")
    two = read_text("; c\n(a\n   ^b 1.0\n   (c ?d))  ; note")
    assert one.forms == two.forms
