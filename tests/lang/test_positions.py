"""``(positions (TYPE ^X ^Y [:radius ^R]) ...)``: read, built, checked, printed."""

from __future__ import annotations

from pathlib import Path

import pytest

from pugu.cli import main
from pugu.domains import resolve
from pugu.errors import PugDefinitionError
from pugu.kb.check import check_documents
from pugu.kb.load import load_problem
from pugu.lang.build import build_document
from pugu.lang.printer import format_file
from pugu.lang.reader import read_text
from pugu.lang.syntax import PositionDef
from pugu.plots.positions import declared_positions

KNOWLEDGE = """
(concepts
  ((near ^id ?c)
   :elements ((cart ^id ?c ^x ?x ^y ?y))
   :veracity (- 1.0 (/ (abs ?x) 10.0))))
"""

SCENARIO = """
(scenario s
  :percepts ((cart ^id C1 ^x 1.0 ^y 2.0 ^size 0.5){percept})
  :goals ((near ^id C1))){extra}
"""


def build(text: str):  # type: ignore[no-untyped-def]
    return build_document(read_text(text, "t.pug"))


def codes(*texts: str) -> list[tuple[str, str]]:
    documents = [
        build_document(read_text(text, f"f{number}.pug"))
        for number, text in enumerate(texts, 1)
    ]
    return [(d.code, d.message) for d in check_documents(documents)]


def test_a_declaration_becomes_records_in_order() -> None:
    module = build("(positions (cart ^x ^y) (zone ^east ^north :radius ^r))").module
    assert module.positions == (
        PositionDef(kind="cart", x="x", y="y", span=None),  # type: ignore[arg-type]
        PositionDef(kind="zone", x="east", y="north", radius="r", span=None),  # type: ignore[arg-type]
    )


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("(positions cart)", "found 'cart': expected a position (TYPE ^X ^Y)"),
        ("(positions ())", "empty position (): expected a position"),
        ("(positions (^x ^y))", "found '^x': expected an entity type first"),
        ("(positions (cart ^x))", "position of cart names 1 of its two coordinates"),
        (
            "(positions (cart x y))",
            "found 'x' in the position of cart: expected an ^attribute",
        ),
        ("(positions (cart ^x ^x))", "uses ^x for both coordinates"),
        ("(positions (cart ^x ^y ^z))", "found '^z' after the coordinates of cart"),
        (
            "(positions (cart ^x ^y :size ^r))",
            "unknown option :size in the position of cart: expected one of :radius",
        ),
        ("(positions (cart ^x ^y :radius))", ":radius has no value"),
        ("(positions (cart ^x ^y :radius 2.0))", "found '2.0' in the position of cart"),
        ("(positions (cart ^x ^y :radius ^r :radius ^s))", "duplicate :radius"),
        (
            "(position (cart ^x ^y))",
            "unknown section 'position': expected one of parameters, functions, "
            "concepts, skills, motives, processes, positions",
        ),
    ],
)
def test_bad_declarations_say_what_was_expected(text: str, message: str) -> None:
    with pytest.raises(PugDefinitionError, match=None) as caught:
        build(text)
    assert message in str(caught.value)
    assert caught.value.span is not None and caught.value.span.line == 1


def test_a_type_declared_twice_is_an_error_naming_the_first() -> None:
    found = codes(KNOWLEDGE + "(positions (cart ^x ^y))", "(positions (cart ^y ^x))")
    assert found == [
        (
            "E122",
            "duplicate position of type cart (first declared at f1.pug:6:13): "
            "expected one declaration per type",
        )
    ]


def test_an_unknown_type_is_a_warning_with_a_suggestion() -> None:
    found = codes(KNOWLEDGE + "(positions (carts ^x ^y))")
    assert found == [
        (
            "W215",
            "position declared for type carts, which no rule, update or percept "
            "mentions: expected a percept type (did you mean cart?)",
        )
    ]


@pytest.mark.parametrize(
    ("percept", "declaration", "expected"),
    [
        ("", "(positions (cart ^x ^y :radius ^size))", []),
        ("", "(positions (cart ^x ^z))", ["percept C1 has no ^z"]),
        (
            " (cart ^id C2 ^x 1.0 ^y north)",
            "(positions (cart ^x ^y))",
            ["percept C2 has a symbol north at ^y"],
        ),
        ("", "(positions (cart ^x ^y :radius ^radius))", ["percept C1 has no ^radius"]),
    ],
)
def test_a_percept_without_numbers_at_its_positions_is_a_warning(
    percept: str, declaration: str, expected: list[str]
) -> None:
    problem = SCENARIO.format(percept=percept, extra="\n" + declaration)
    found = codes(KNOWLEDGE, problem)
    assert [code for code, _ in found] == ["W216"] * len(expected)
    for (_, message), start in zip(found, expected, strict=True):
        assert message.startswith(start)
        assert message.endswith(
            "expected a number, or it cannot be drawn in the world frame"
        )


def test_the_declaration_may_be_in_the_problem_file(tmp_path: Path) -> None:
    (tmp_path / "k.pug").write_text(KNOWLEDGE, encoding="utf-8")
    text = SCENARIO.format(percept="", extra="\n(positions (cart ^x ^y :radius ^size))")
    text = text.replace("(scenario s", '(scenario s\n  :knowledge ("k.pug")')
    (tmp_path / "s.pug").write_text(text, encoding="utf-8")
    declared = declared_positions(load_problem(tmp_path / "s.pug"))
    assert list(declared) == ["cart"] and declared["cart"].radius == "size"


def test_the_drone_declares_its_positions() -> None:
    declared = declared_positions(load_problem(resolve("drone/deliver")))
    assert [(p.kind, p.x, p.y, p.radius) for p in declared.values()] == [
        ("drone", "x", "y", "radius"),
        ("zone", "x", "y", "radius"),
        ("site", "x", "y", "radius"),
        ("pad", "x", "y", "radius"),
    ]


def test_fmt_prints_a_declaration_canonically(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    messy = "(positions   (cart ^x\n ^y)   ; the cart\n (zone ^x ^y\n   :radius ^r))\n"
    canonical = "(positions\n  (cart ^x ^y)  ; the cart\n  (zone ^x ^y :radius ^r))\n"
    path = tmp_path / "k.pug"
    path.write_text(messy, encoding="utf-8")
    assert main(["fmt", str(path)]) == 0
    assert capsys.readouterr().out == canonical
    assert format_file(read_text(canonical, "k.pug")) == canonical
    assert build(canonical).module == build(messy).module
