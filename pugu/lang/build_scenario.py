"""The builder for problem files: ``(scenario NAME :field VALUE ...)``.

Fields: ``:knowledge ("file.pug" ...)`` (paths relative to the problem file),
``:percepts`` (typed entities with ``^attributes``), ``:controls`` (control
attributes per entity type with cap ranges ``(LOW HIGH)``), ``:goals`` (belief
patterns), ``:settings ((NAME VALUE) ...)`` (thresholds, limits and named
parameters), ``:noise ((TYPE ^ATTRIBUTE DEVIATION ...) ...)`` (standard
deviations a world adds: relative on a control attribute, in the attribute's
units on any other) and ``:tolerances ((TYPE ^ATTRIBUTE TOLERANCE ...) ...)``
(how far a perceived attribute may be from the prediction before execution
replans). Both are read by the knowledge world (docs/execution.md).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pugu.lang.build_terms import (
    as_list,
    as_symbol,
    attribute_pairs,
    build_field_values,
    build_pattern,
    build_value,
    describe,
    fail,
)
from pugu.lang.sexpr import AtomKind, SAtom, SExpr, SList
from pugu.lang.span import Span
from pugu.lang.syntax import (
    AttributeNumber,
    ControlSpec,
    Percept,
    ScenarioDef,
    Setting,
)


def _knowledge(sexpr: SExpr) -> tuple[tuple[str, Span], ...]:
    paths: list[tuple[str, Span]] = []
    for item in as_list(sexpr, 'a list of file names ("file.pug" ...)').items:
        if not (isinstance(item, SAtom) and item.kind is AtomKind.STRING):
            raise fail(f"found {describe(item)}", "a file name in quotes", item)
        paths.append((item.name, item.span))
    return tuple(paths)


def build_percept(sexpr: SExpr) -> Percept:
    """``(type ^id NAME ^attr VALUE ...)`` with constant values."""
    items = as_list(sexpr, "a percept (TYPE ^id NAME ^ATTRIBUTE VALUE ...)").items
    if not items:
        raise fail("empty percept ()", "(TYPE ^id NAME ...)", sexpr)
    kind = as_symbol(items[0], "a percept type")
    ident: str | None = None
    attrs: list[tuple[str, float | str]] = []
    for key, value in attribute_pairs(items[1:]):
        if key.name == "id":
            if ident is not None:
                raise fail("duplicate ^id", "one ^id per percept", key)
            ident = as_symbol(value, "an entity name such as R1")
        elif any(name == key.name for name, _ in attrs):
            raise fail(f"duplicate ^{key.name}", "each attribute once", key)
        else:
            attrs.append((key.name, build_value(value)))
    if ident is None:
        raise fail(f"percept ({kind} ...) has no ^id", "^id NAME", sexpr)
    return Percept(kind, ident, tuple(attrs), sexpr.span)


def _controls_of(sexpr: SExpr) -> tuple[ControlSpec, ...]:
    items = as_list(sexpr, "(TYPE ^ATTRIBUTE (LOW HIGH) ...)").items
    if not items:
        raise fail("empty control clause ()", "(TYPE ^ATTRIBUTE (LOW HIGH) ...)", sexpr)
    kind = as_symbol(items[0], "an entity type")
    specs: list[ControlSpec] = []
    for key, value in attribute_pairs(items[1:]):
        bounds = as_list(value, "a cap range (LOW HIGH)")
        numbers = [
            b.number
            for b in bounds.items
            if isinstance(b, SAtom) and b.kind is AtomKind.NUMBER
        ]
        if len(bounds.items) != 2 or len(numbers) != 2:
            raise fail("bad cap range", "two numbers (LOW HIGH)", bounds)
        if numbers[0] > numbers[1]:
            raise fail(
                f"cap range ({numbers[0]} {numbers[1]}) is empty", "LOW <= HIGH", bounds
            )
        specs.append(ControlSpec(kind, key.name, numbers[0], numbers[1], key.span))
    return tuple(specs)


def _controls(sexpr: SExpr) -> tuple[ControlSpec, ...]:
    clauses = as_list(sexpr, "a list of control clauses").items
    return tuple(spec for clause in clauses for spec in _controls_of(clause))


def _numbers_of(sexpr: SExpr, what: str, positive: bool) -> list[AttributeNumber]:
    form = f"(TYPE ^ATTRIBUTE {what.upper()} ...)"
    items = as_list(sexpr, form).items
    if not items:
        raise fail("empty clause ()", form, sexpr)
    kind = as_symbol(items[0], "an entity type")
    found: list[AttributeNumber] = []
    for key, value in attribute_pairs(items[1:]):
        if not isinstance(value, SAtom) or value.kind is not AtomKind.NUMBER:
            raise fail(f"found {describe(value)}", f"a {what} (a number)", value)
        number = value.number
        if number < 0 or (positive and number == 0):
            sign = "positive" if positive else "not negative"
            raise fail(f"{what} {number:g}", f"a {what} that is {sign}", value)
        if any(n.attr == key.name for n in found):
            raise fail(f"duplicate ^{key.name}", "each attribute once", key)
        found.append(AttributeNumber(kind, key.name, number, key.span))
    return found


def _attribute_numbers(
    what: str, positive: bool
) -> Callable[[SExpr], tuple[AttributeNumber, ...]]:
    def build(sexpr: SExpr) -> tuple[AttributeNumber, ...]:
        clauses = as_list(sexpr, f"a list of {what} clauses").items
        return tuple(
            n for clause in clauses for n in _numbers_of(clause, what, positive)
        )

    return build


def build_setting(sexpr: SExpr) -> Setting:
    """``(NAME VALUE)``."""
    pair = as_list(sexpr, "a setting (NAME VALUE)")
    if len(pair.items) != 2:
        raise fail(f"setting has {len(pair.items)} items", "(NAME VALUE)", pair)
    name = as_symbol(pair.items[0], "a setting name")
    return Setting(name, build_value(pair.items[1]), pair.span)


def _many(builder: Callable[[SExpr], Any]) -> Callable[[SExpr], tuple[Any, ...]]:
    def build_all(sexpr: SExpr) -> tuple[Any, ...]:
        return tuple(builder(item) for item in as_list(sexpr, "a list").items)

    return build_all


_FIELDS: dict[str, Callable[[SExpr], Any]] = {
    "knowledge": _knowledge,
    "percepts": _many(build_percept),
    "controls": _controls,
    "goals": _many(lambda item: build_pattern(item, negatable=True)),
    "settings": _many(build_setting),
    "noise": _attribute_numbers("deviation", positive=False),
    "tolerances": _attribute_numbers("tolerance", positive=True),
}

SCENARIO_FIELDS = tuple(_FIELDS)
"""The fields a ``(scenario NAME ...)`` form accepts, in canonical order."""


def build_scenario(form: SList) -> ScenarioDef:
    """``(scenario NAME :knowledge ... :percepts ... :goals ...)``."""
    if len(form.items) < 2:
        raise fail("scenario has no name", "(scenario NAME :field VALUE ...)", form)
    name = as_symbol(form.items[1], "a scenario name")
    values = build_field_values(form.items[2:], _FIELDS, f"scenario {name}")
    return ScenarioDef(name=name, span=form.span, **values)
