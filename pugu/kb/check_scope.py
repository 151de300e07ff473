"""Variable scoping and expression checks for rules and functions.

The scoping rules follow the matcher (`pugu.match`): a rule's variables are
bound by its ``:elements``, then its ``:conditions`` in order (ids and
attribute slots), then its ``:binds`` in order; ``:tests`` and the rule's
expressions see all of them. A negated condition binds nothing: its
variables must already be bound by ``:elements`` or an earlier condition,
because the matcher only looks up a negated belief by its ground ids. A
skill's or process's ``?parameters`` count as bound (intentions pass them),
but a parameter no pattern binds draws a warning. A concept's or motive's
head, a skill's ``:target`` and every update's ``^id`` may use only bound
variables. A function body sees its parameters and its earlier binds.

Expressions are checked node by node: every call names a builtin or a
function of the knowledge file with the right number of arguments, no
arithmetic takes a symbol constant, ``$MISMATCH`` appears only in a skill's
``:control`` (not in its ``:integral`` or ``:derivative`` gains), every
other ``$name`` is a declared parameter, a distribution (``gaussian``,
``uniform``) is the whole value of a ``:control`` or process ``:changes``
attribute and nowhere else, and no expression nests deeper than the
compiler's limit.
"""

from __future__ import annotations

from pugu.expr.builtins import BUILTINS, DISTRIBUTIONS, Builtin, Emit
from pugu.expr.validate import MAX_NESTING
from pugu.kb.check_index import (
    Index,
    RuleDef,
    elements_of,
    error,
    pattern_vars,
    suggest,
    walk_depth,
    warning,
)
from pugu.kb.diagnostics import Diagnostic
from pugu.lang.syntax import (
    MISMATCH,
    Call,
    ConceptDef,
    Expr,
    FunctionDef,
    MotiveDef,
    Pattern,
    ProcessDef,
    SkillDef,
    Special,
    Sym,
    Update,
    Var,
)
from pugu.records import record

_SYMBOLS_ALLOWED = frozenset({"=", "/="})
"""Builtins besides the logic forms that may compare symbol constants."""


@record
class _Place:
    """Where an expression stands: the rule, the field, what binds there."""

    label: str
    field: str
    bound: frozenset[str]
    binders: str
    mismatch: bool = False
    top: Expr | None = None
    """The value of a control or change: the one node a distribution may be."""

    def at(self, field: str, bound: set[str], *, mismatch: bool = False) -> _Place:
        return _Place(self.label, field, frozenset(bound), self.binders, mismatch)

    def valued(self, top: Expr) -> _Place:
        return _Place(
            self.label, self.field, self.bound, self.binders, self.mismatch, top
        )


def check_rule_scope(label: str, rule: RuleDef, index: Index) -> list[Diagnostic]:
    """Scoping and expression diagnostics for one concept, skill, motive or process."""
    params = rule.params if isinstance(rule, SkillDef | ProcessDef) else ()
    binders = ":elements, :conditions or an earlier :binds"
    if isinstance(rule, MotiveDef):
        binders = ":conditions or an earlier :binds"
    if params:
        binders = "a parameter, " + binders
    place = _Place(label, "", frozenset(), binders)
    out: list[Diagnostic] = []
    matched = _match_patterns(rule, {p.name for p in params}, place, out)
    for param in params:
        if param.name not in matched:
            out.append(
                warning(
                    "W201",
                    f"parameter ?{param.name} of {label} is bound by no pattern: "
                    "expected it in :elements or :conditions",
                    param.span,
                )
            )
    bound = matched | {p.name for p in params}
    out.extend(_check_binds(rule.binds, bound, place, index))
    for test in rule.tests:
        out.extend(check_expr(test, place.at(":tests", bound), index))
    out.extend(_check_rule_fields(rule, bound, place, index))
    return out


def _match_patterns(
    rule: RuleDef, params: set[str], place: _Place, out: list[Diagnostic]
) -> set[str]:
    """The variables the patterns bind; reports unbound negated variables."""
    matched: set[str] = set()
    for pattern in elements_of(rule):
        matched.update(v.name for v in pattern_vars(pattern))
    for pattern in rule.conditions:
        if not pattern.negated:
            matched.update(v.name for v in pattern_vars(pattern))
            continue
        for var in pattern_vars(pattern):
            if var.name not in matched | params:
                out.append(
                    error(
                        "E101",
                        f"unbound variable ?{var.name} in a negated condition of "
                        f"{place.label}: expected it bound by :elements or an "
                        "earlier condition (a negated condition binds nothing)",
                        var.span,
                    )
                )
    return matched


def _check_binds(
    binds: tuple[tuple[str, Expr], ...], bound: set[str], place: _Place, index: Index
) -> list[Diagnostic]:
    """Check each bind in scope of what came before it; extends `bound`."""
    out: list[Diagnostic] = []
    for name, expr in binds:
        out.extend(check_expr(expr, place.at(f":binds ?{name}", bound), index))
        bound.add(name)
    return out


def _check_rule_fields(
    rule: RuleDef, bound: set[str], place: _Place, index: Index
) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    match rule:
        case ConceptDef(head=head, veracity=veracity):
            out.extend(_check_pattern(head, "the head", bound, place))
            if veracity is not None:
                out.extend(check_expr(veracity, place.at(":veracity", bound), index))
        case MotiveDef(head=head, function=function):
            out.extend(_check_pattern(head, "the head", bound, place))
            out.extend(check_expr(function, place.at(":function", bound), index))
        case SkillDef(control=control, target=target):
            for update in control:
                out.extend(_check_update(update, ":control", bound, place, index))
            for gain in rule.integral:
                out.extend(_check_update(gain, ":integral", bound, place, index))
            for gain in rule.derivative:
                out.extend(_check_update(gain, ":derivative", bound, place, index))
            out.extend(_check_pattern(target, ":target", bound, place))
        case ProcessDef(changes=changes):
            for update in changes:
                out.extend(_check_update(update, ":changes", bound, place, index))
    return out


def _check_pattern(
    pattern: Pattern, field: str, bound: set[str], place: _Place
) -> list[Diagnostic]:
    return [
        _unbound(var, place.at(field, bound))
        for var in pattern_vars(pattern)
        if var.name not in bound
    ]


def _check_update(
    update: Update, field: str, bound: set[str], place: _Place, index: Index
) -> list[Diagnostic]:
    inner = place.at(field, bound, mismatch=field == ":control")
    out: list[Diagnostic] = []
    if isinstance(update.ident, Var) and update.ident.name not in bound:
        out.append(_unbound(update.ident, inner))
    for _, expr in update.values:
        out.extend(check_expr(expr, inner.valued(expr), index))
    return out


def check_function_scope(function: FunctionDef, index: Index) -> list[Diagnostic]:
    """A function body may use its parameters and its earlier binds only."""
    bound = {p.name for p in function.params}
    place = _Place(
        f"function {function.name}",
        "",
        frozenset(),
        "a parameter or an earlier :binds",
    )
    out = _check_binds(function.binds, bound, place, index)
    out.extend(check_expr(function.value, place.at(":value", bound), index))
    return out


def check_expr(expr: Expr, place: _Place, index: Index) -> list[Diagnostic]:
    """Diagnostics for every node of `expr` standing at `place`."""
    out: list[Diagnostic] = []
    deepest = 0
    for node, depth in walk_depth(expr):
        if depth > MAX_NESTING >= deepest:
            out.append(_too_deep(node, place))
        deepest = max(deepest, depth)
        match node:
            case Var(name=name) if name not in place.bound:
                out.append(_unbound(node, place))
            case Special():
                out.extend(_check_special(node, place, index))
            case Call():
                out.extend(_check_call(node, place, index))
            case _:
                pass
    return out


def _too_deep(node: Expr, place: _Place) -> Diagnostic:
    return error(
        "E117",
        f"expression in {place.field} of {place.label} nested deeper than the "
        f"limit of {MAX_NESTING} levels: expected a flatter expression (move "
        "parts into :binds or functions)",
        node.span,
    )


def _unbound(var: Var, place: _Place) -> Diagnostic:
    return error(
        "E101",
        f"unbound variable ?{var.name} in {place.field} of {place.label}: "
        f"expected a variable bound by {place.binders}"
        f"{suggest(var.name, place.bound)}",
        var.span,
    )


def _check_special(node: Special, place: _Place, index: Index) -> list[Diagnostic]:
    where = f"{place.field} of {place.label}"
    if node.name == MISMATCH:
        if place.mismatch:
            return []
        return [
            error(
                "E109",
                f"$MISMATCH in {where}: expected it only in a skill's :control, "
                "where it is the mismatch of the skill's target",
                node.span,
            )
        ]
    if node.name in index.parameters:
        return []
    return [
        error(
            "E110",
            f"unknown parameter ${node.name} in {where}: expected a parameter "
            f"declared in (parameters ...){suggest(node.name, index.parameters)}",
            node.span,
        )
    ]


def _check_call(node: Call, place: _Place, index: Index) -> list[Diagnostic]:
    builtin = BUILTINS.get(node.op)
    if builtin is not None and node.op in DISTRIBUTIONS and node is not place.top:
        return [_misplaced_distribution(node, place)]
    if builtin is not None:
        return _check_builtin_call(node, builtin, place)
    function = index.functions.get(node.op)
    if function is None:
        names = [*BUILTINS, *index.functions]
        return [
            error(
                "E102",
                f"unknown function {node.op} in {place.field} of {place.label}: "
                "expected a builtin or a function of the (functions ...) section"
                f"{suggest(node.op, names)}",
                node.span,
            )
        ]
    if len(node.args) == len(function.params):
        return []
    params = " ".join(f"?{p.name}" for p in function.params)
    return [_arity(node, str(len(function.params)), f"({node.op} {params})".strip())]


def _check_builtin_call(
    node: Call, builtin: Builtin, place: _Place
) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    if not builtin.accepts(len(node.args)):
        out.append(_arity(node, builtin.arity_text(), ""))
    if builtin.emit is Emit.LOGIC or builtin.name in _SYMBOLS_ALLOWED:
        return out
    for arg in node.args:
        if isinstance(arg, Sym):
            out.append(
                error(
                    "E111",
                    f"symbol {arg.name} used as a number by {node.op} in "
                    f"{place.field} of {place.label}: expected a number, a "
                    "?variable or an expression (symbols compare only with = "
                    "and /=)",
                    arg.span,
                )
            )
    return out


def _misplaced_distribution(node: Call, place: _Place) -> Diagnostic:
    return error(
        "E123",
        f"distribution ({node.op} ...) in {place.field} of {place.label}: "
        "expected a distribution only as the whole value of a skill's :control "
        "or a process's :changes attribute, as in ^turn-rate (gaussian MEAN SD)",
        node.span,
    )


def _arity(node: Call, expected: str, signature: str) -> Diagnostic:
    count = len(node.args)
    noun = "argument" if count == 1 else "arguments"
    shape = f", as in {signature}" if signature else ""
    return error(
        "E103",
        f"{node.op} called with {count} {noun}: expected {expected}{shape}",
        node.span,
    )
