"""Builders for the small pieces of the language: terms, expressions, patterns.

Each function takes one s-expression and returns a syntax record, or raises a
`PugDefinitionError` pointing at the offending text and saying what was
expected. The form builders in `pugu.lang.build` are made from these.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from pugu.errors import PugDefinitionError
from pugu.lang.nearby import closest
from pugu.lang.sexpr import AtomKind, SAtom, SExpr, SList
from pugu.lang.span import quoted
from pugu.lang.syntax import (
    Binds,
    Call,
    Cond,
    Expr,
    If,
    Num,
    Pattern,
    Special,
    Sym,
    Term,
    Update,
    Value,
    Var,
)


def fail(what: str, expected: str, at: SExpr) -> PugDefinitionError:
    """A definition error at `at`: ``what``, then ``expected ...``."""
    return PugDefinitionError(f"{what}: expected {expected}", at.span)


def describe(sexpr: SExpr) -> str:
    """A short quotation of `sexpr` for messages."""
    if isinstance(sexpr, SAtom):
        return quoted(sexpr.text)
    return "a list" if sexpr.items else "an empty list"


def as_list(sexpr: SExpr, expected: str) -> SList:
    """`sexpr` if it is a list, else an error saying `expected`."""
    if not isinstance(sexpr, SList):
        raise fail(f"found {describe(sexpr)}", expected, sexpr)
    return sexpr


def as_symbol(sexpr: SExpr, expected: str) -> str:
    """The text of `sexpr` if it is a plain symbol."""
    if not (isinstance(sexpr, SAtom) and sexpr.kind is AtomKind.SYMBOL):
        raise fail(f"found {describe(sexpr)}", expected, sexpr)
    return sexpr.text


def build_term(sexpr: SExpr) -> Term:
    """A pattern slot: a ``?variable``, a number or a symbol."""
    if isinstance(sexpr, SAtom):
        match sexpr.kind:
            case AtomKind.VARIABLE:
                return Var(sexpr.name, sexpr.span)
            case AtomKind.NUMBER:
                return Num(sexpr.number, sexpr.span)
            case AtomKind.SYMBOL:
                return Sym(sexpr.text, sexpr.span)
            case _:
                pass
    raise fail(f"found {describe(sexpr)}", "a ?variable, a number or a symbol", sexpr)


def build_value(sexpr: SExpr) -> Value:
    """A constant value in a percept or setting: a number or a symbol."""
    if isinstance(sexpr, SAtom) and sexpr.kind is AtomKind.NUMBER:
        return sexpr.number
    if isinstance(sexpr, SAtom) and sexpr.kind is AtomKind.SYMBOL:
        return sexpr.text
    raise fail(f"found {describe(sexpr)}", "a number or a symbol", sexpr)


def build_expr(sexpr: SExpr) -> Expr:
    """An expression: a constant, a variable, a special, or an operator call."""
    if isinstance(sexpr, SAtom):
        return _build_atom_expr(sexpr)
    if not sexpr.items:
        raise fail("empty expression ()", "(OPERATOR ARGUMENT ...)", sexpr)
    op = as_symbol(sexpr.items[0], "an operator or function name")
    if op == "cond":
        return _build_cond(sexpr)
    if op == "if":
        if len(sexpr.items) != 4:
            raise fail(
                f"if takes 3 arguments, found {len(sexpr.items) - 1}",
                "(if TEST THEN ELSE)",
                sexpr,
            )
        test, then, orelse = (build_expr(item) for item in sexpr.items[1:])
        return If(test, then, orelse, sexpr.span)
    return Call(op, tuple(build_expr(item) for item in sexpr.items[1:]), sexpr.span)


def _build_atom_expr(atom: SAtom) -> Expr:
    match atom.kind:
        case AtomKind.NUMBER:
            return Num(atom.number, atom.span)
        case AtomKind.SYMBOL:
            return Sym(atom.text, atom.span)
        case AtomKind.VARIABLE:
            return Var(atom.name, atom.span)
        case AtomKind.SPECIAL:
            return Special(atom.name, atom.span)
        case _:
            raise fail(
                f"found {describe(atom)} in an expression",
                "a number, a symbol, a ?variable, a $special or a list",
                atom,
            )


def _build_cond(sexpr: SList) -> Cond:
    clauses: list[tuple[Expr, Expr]] = []
    default: Expr | None = None
    for clause in sexpr.items[1:]:
        pair = as_list(clause, "a cond clause (TEST VALUE)")
        if len(pair.items) != 2:
            raise fail(f"cond clause has {len(pair.items)} items", "(TEST VALUE)", pair)
        if default is not None:
            raise fail("cond clause after the (t ...) clause", "t to be last", pair)
        test, value = pair.items
        if (
            isinstance(test, SAtom)
            and test.kind is AtomKind.SYMBOL
            and test.text == "t"
        ):
            default = build_expr(value)
        else:
            clauses.append((build_expr(test), build_expr(value)))
    if not clauses and default is None:
        raise fail("cond with no clauses", "(cond (TEST VALUE) ... (t VALUE))", sexpr)
    return Cond(tuple(clauses), default, sexpr.span)


def build_pattern(sexpr: SExpr, *, negatable: bool = False) -> Pattern:
    """``(name ^id ID ^attr TERM ...)``, or ``(not PATTERN)`` when `negatable`."""
    items = as_list(sexpr, "a pattern (NAME ^id ID ^ATTRIBUTE VALUE ...)").items
    if not items:
        raise fail("empty pattern ()", "(NAME ^id ID ...)", sexpr)
    name = as_symbol(items[0], "a type or concept name")
    if name == "not":
        if not negatable:
            raise fail("(not ...) is not allowed here", "a positive pattern", sexpr)
        if len(items) != 2:
            raise fail(f"not takes 1 pattern, found {len(items) - 1}", "(not P)", sexpr)
        inner = build_pattern(items[1])
        return Pattern(
            inner.name, inner.ids, inner.attrs, sexpr.span, True, inner.relation
        )
    ids: tuple[Term, ...] = ()
    relation = False
    attrs: list[tuple[str, Term]] = []
    for key, value in attribute_pairs(items[1:]):
        if key.name == "id":
            if ids:
                raise fail("duplicate ^id", "one ^id per pattern", key)
            relation = isinstance(value, SList)
            ids = _build_ids(value)
        else:
            if any(existing == key.name for existing, _ in attrs):
                raise fail(f"duplicate ^{key.name}", "each attribute once", key)
            attrs.append((key.name, build_term(value)))
    return Pattern(name, ids, tuple(attrs), sexpr.span, False, relation)


def _build_ids(value: SExpr) -> tuple[Term, ...]:
    if isinstance(value, SList):
        if not value.items:
            raise fail("empty ^id list", "(ID ID ...)", value)
        return tuple(build_term(item) for item in value.items)
    return (build_term(value),)


def attribute_pairs(items: tuple[SExpr, ...]) -> list[tuple[SAtom, SExpr]]:
    """Split ``^a x ^b y`` into pairs, checking that each key is an attribute."""
    pairs: list[tuple[SAtom, SExpr]] = []
    index = 0
    while index < len(items):
        key = items[index]
        if not (isinstance(key, SAtom) and key.kind is AtomKind.ATTRIBUTE):
            raise fail(f"found {describe(key)}", "an ^attribute name", key)
        if index + 1 >= len(items):
            raise fail(f"^{key.name} has no value", "^ATTRIBUTE VALUE", key)
        pairs.append((key, items[index + 1]))
        index += 2
    return pairs


def build_update(sexpr: SExpr) -> Update:
    """``(type ^id ?x ^attr EXPR ...)``: one entity's controls or changes."""
    items = as_list(sexpr, "(TYPE ^id ?x ^ATTRIBUTE EXPRESSION ...)").items
    if not items:
        raise fail("empty clause ()", "(TYPE ^id ?x ^ATTRIBUTE EXPRESSION ...)", sexpr)
    kind = as_symbol(items[0], "an entity type")
    ident: Term | None = None
    values: list[tuple[str, Expr]] = []
    for key, value in attribute_pairs(items[1:]):
        if key.name == "id":
            if ident is not None:
                raise fail("duplicate ^id", "one ^id per clause", key)
            ident = build_term(value)
        elif any(name == key.name for name, _ in values):
            raise fail(f"duplicate ^{key.name}", "each attribute once", key)
        else:
            values.append((key.name, build_expr(value)))
    if ident is None:
        raise fail(f"({kind} ...) has no ^id", "^id naming the entity", sexpr)
    if not values:
        raise fail(f"({kind} ...) sets no attribute", "^ATTRIBUTE EXPRESSION", sexpr)
    return Update(kind, ident, tuple(values), sexpr.span)


def build_binds(sexpr: SExpr) -> Binds:
    """``((?x EXPR) ...)``, evaluated in order."""
    pairs: list[tuple[str, Expr]] = []
    for item in as_list(sexpr, "a list of (?VARIABLE EXPRESSION)").items:
        pair = as_list(item, "(?VARIABLE EXPRESSION)")
        if len(pair.items) != 2:
            raise fail(
                f"bind has {len(pair.items)} items", "(?VARIABLE EXPRESSION)", pair
            )
        var, expr = pair.items
        if not (isinstance(var, SAtom) and var.kind is AtomKind.VARIABLE):
            raise fail(f"found {describe(var)}", "a ?variable to bind", var)
        pairs.append((var.name, build_expr(expr)))
    return tuple(pairs)


def build_params(items: tuple[SExpr, ...]) -> tuple[Var, ...]:
    """The ``?variables`` after a skill, process or function name."""
    params: list[Var] = []
    for item in items:
        if not (isinstance(item, SAtom) and item.kind is AtomKind.VARIABLE):
            raise fail(f"found {describe(item)}", "a ?variable parameter", item)
        if any(p.name == item.name for p in params):
            raise fail(f"duplicate parameter {item.text}", "distinct parameters", item)
        params.append(Var(item.name, item.span))
    return tuple(params)


def build_field_values(
    items: tuple[SExpr, ...],
    builders: Mapping[str, Callable[[SExpr], Any]],
    label: str,
) -> dict[str, Any]:
    """Build ``:field VALUE`` pairs with `builders`, keyed by field name.

    Unknown fields, duplicates and a field with no value are errors at the
    field's span; the message names `label` (``skill move-to``) and lists the
    fields the form accepts.
    """
    seen: dict[str, SAtom] = {}
    values: dict[str, Any] = {}
    for index in range(0, len(items), 2):
        key = items[index]
        if not (isinstance(key, SAtom) and key.kind is AtomKind.FIELD):
            raise fail(f"in {label}: found {describe(key)}", "a :field name", key)
        if key.name not in builders:
            allowed = " ".join(f":{name}" for name in builders)
            near = closest(key.name, builders)
            hint = f" (did you mean :{near}?)" if near else ""
            raise fail(
                f"in {label}: unknown field {key.text}", f"one of {allowed}{hint}", key
            )
        if key.name in seen:
            first = seen[key.name].span.location()
            raise fail(
                f"in {label}: duplicate field {key.text} (first at {first})",
                "each field once",
                key,
            )
        if index + 1 >= len(items):
            raise fail(
                f"in {label}: field {key.text} has no value", f"{key.text} VALUE", key
            )
        seen[key.name] = key
        values[key.name] = builders[key.name](items[index + 1])
    return values
