"""Static checks of an expression before it is compiled or interpreted.

`check_expr` walks a syntax tree once and rejects, at the offending span,
everything the compiler must never see: a call of a name that is neither a
builtin nor a user function, a call with the wrong number of arguments, an
unknown ``$parameter``, ``$MISMATCH`` where it is not available, a
``?variable`` out of scope (inside a function body), a non-finite number, and
nesting deeper than `MAX_NESTING`. The interpreter shares the lookups
(`resolve_call`, `parameter_value`), so both report the same errors.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from pugu.errors import PugDefinitionError, PugResourceError
from pugu.expr.builtins import BUILTINS, SPECIAL_FORMS, Builtin
from pugu.lang.syntax import MISMATCH, Call, Cond, Expr, If, Num, Special, Value, Var
from pugu.records import record

MAX_NESTING = 100
"""Deepest nesting of calls, ``cond`` and ``if`` in one expression.

Generated Python nests one parenthesis per level, and CPython's parser stops
at 200; the limit keeps well inside that.
"""

RESERVED = frozenset(BUILTINS) | frozenset(SPECIAL_FORMS) | {"t"}
"""Names a user function may not take: builtins, special forms and ``t``."""


@record
class Scope:
    """What an expression may name.

    `arities` gives the user functions and their parameter counts. `variables`
    lists the ``?variables`` in scope, in binding order, or is None where
    variables are bound at run time (a rule's bindings). `mismatch` says
    whether ``$MISMATCH`` is available (not inside a function body).
    """

    label: str
    arities: Mapping[str, int]
    params: Mapping[str, Value]
    variables: tuple[str, ...] | None = None
    mismatch: bool = True


def check_expr(expr: Expr, scope: Scope) -> list[Call]:
    """Check `expr` against `scope`; return its calls of user functions.

    Raises:
        PugDefinitionError: at the first name, arity or scope problem.
        PugResourceError: if the expression nests deeper than `MAX_NESTING`.
    """
    calls: list[Call] = []
    _check(expr, scope, 1, calls)
    return calls


def _check(expr: Expr, scope: Scope, depth: int, calls: list[Call]) -> None:
    if depth > MAX_NESTING:
        raise PugResourceError(
            f"in {scope.label}: expression nested deeper than the limit of "
            f"{MAX_NESTING} levels",
            expr.span,
        )
    match expr:
        case Num():
            check_number(expr, scope.label)
        case Var():
            _check_variable(expr, scope)
        case Special():
            parameter_value(expr, scope.params, scope.label, scope.mismatch)
        case Call():
            if isinstance(resolve_call(expr, scope.arities, scope.label), int):
                calls.append(expr)
            for arg in expr.args:
                _check(arg, scope, depth + 1, calls)
        case Cond():
            for test, value in expr.clauses:
                _check(test, scope, depth + 1, calls)
                _check(value, scope, depth + 1, calls)
            if expr.default is not None:
                _check(expr.default, scope, depth + 1, calls)
        case If():
            for part in (expr.test, expr.then, expr.orelse):
                _check(part, scope, depth + 1, calls)
        case _:  # Sym: an inert string constant
            pass


def check_number(num: Num, label: str) -> None:
    """Reject a non-finite literal (the reader never makes one)."""
    if not math.isfinite(num.value):
        raise PugDefinitionError(
            f"in {label}: number {num.value!r} is not finite: expected a finite number",
            num.span,
        )


def _check_variable(var: Var, scope: Scope) -> None:
    if scope.variables is None or var.name in scope.variables:
        return
    if scope.variables:
        known = " ".join(f"?{name}" for name in scope.variables)
        expected = f"one of {known} (its parameters and earlier :binds)"
    else:
        expected = "no variables: it has no parameters or :binds"
    raise PugDefinitionError(
        f"in {scope.label}: unbound variable ?{var.name}: expected {expected}",
        var.span,
    )


def resolve_call(call: Call, arities: Mapping[str, int], label: str) -> Builtin | int:
    """The builtin that `call` names, or the arity of the user function it names.

    Raises:
        PugDefinitionError: for an unknown name or a wrong number of arguments.
    """
    count = len(call.args)
    builtin = BUILTINS.get(call.op)
    if builtin is not None:
        if not builtin.accepts(count):
            raise _arity_error(call, builtin.arity_text(), label)
        return builtin
    arity = arities.get(call.op)
    if arity is None:
        raise PugDefinitionError(
            f"in {label}: unknown function {call.op!r}: expected one of the "
            "builtins or a function defined in the functions section",
            call.span,
        )
    if count != arity:
        raise _arity_error(call, str(arity), label)
    return arity


def _arity_error(call: Call, arity: str, label: str) -> PugDefinitionError:
    noun = "argument" if arity == "1" else "arguments"
    return PugDefinitionError(
        f"in {label}: {call.op} takes {arity} {noun}, found {len(call.args)}",
        call.span,
    )


def parameter_value(
    special: Special, params: Mapping[str, Value], label: str, mismatch: bool
) -> Value:
    """The constant a ``$parameter`` stands for (0.0 for an allowed ``$MISMATCH``).

    Raises:
        PugDefinitionError: for ``$MISMATCH`` where it is not available, an
            unknown parameter, or a parameter whose value is not finite.
    """
    if special.name == MISMATCH:
        if not mismatch:
            raise PugDefinitionError(
                f"in {label}: $MISMATCH is not available here: expected it only "
                "in a rule (pass it to a function as an argument)",
                special.span,
            )
        return 0.0
    if special.name not in params:
        known = " ".join(f"${name}" for name in params) or "none are defined"
        raise PugDefinitionError(
            f"in {label}: unknown parameter ${special.name}: expected $MISMATCH "
            f"or a parameter of the parameters section ({known})",
            special.span,
        )
    value = params[special.name]
    if isinstance(value, str):
        return value
    number = float(value)
    if not math.isfinite(number):
        raise PugDefinitionError(
            f"in {label}: parameter ${special.name} is {number!r}: expected a "
            "finite number",
            special.span,
        )
    return number
