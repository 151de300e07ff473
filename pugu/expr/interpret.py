"""The reference interpreter: a tiny tree walker with the compiler's semantics.

It is the oracle of the differential tests and the compiler's fallback for
explaining a failure: when a compiled evaluator raises, the same evaluation is
replayed here to name the failing operation. Arguments are evaluated left to
right before the operation (``and``, ``or``, ``cond`` and ``if`` evaluate only
what they need); arithmetic folds left from the operator's identity;
comparisons and ``not`` yield 1.0 or 0.0; a ``cond`` with no true clause and no
``t`` clause is 0.0. Functions are assumed to have passed `build_library`'s
checks (in particular, no recursion).
"""

from __future__ import annotations

import operator
from collections.abc import Callable, Mapping, Sequence
from functools import reduce
from typing import Any

from pugu.expr.builtins import Builtin, Emit
from pugu.expr.failure import evaluation_error, finish, operation_text, reason
from pugu.expr.validate import check_number, parameter_value, resolve_call
from pugu.lang.span import Span
from pugu.lang.syntax import (
    MISMATCH,
    Call,
    Cond,
    Expr,
    FunctionDef,
    If,
    Num,
    Special,
    Sym,
    Value,
    Var,
)
from pugu.records import record

_OPERATORS: dict[str, Callable[[Any, Any], Any]] = {
    "+": operator.add,
    "-": operator.sub,
    "*": operator.mul,
    "/": operator.truediv,
    "<": operator.lt,
    ">": operator.gt,
    "<=": operator.le,
    ">=": operator.ge,
    "==": operator.eq,
    "!=": operator.ne,
}
_IDENTITIES = {"+": -0.0, "*": 1.0}


class _Failure(Exception):
    """A failed operation, on its way up to the rule's expression."""

    def __init__(self, what: str, span: Span, where: tuple[str, ...] = ()) -> None:
        super().__init__(what)
        self.what = what
        self.span = span
        self.where = where


def evaluate(
    expr: Expr,
    env: Mapping[str, Value],
    mismatch: float,
    functions: Mapping[str, FunctionDef],
    params: Mapping[str, Value],
    *,
    label: str = "expression",
) -> Value:
    """The value of `expr` under the bindings `env`, walking the tree.

    `env` maps variable names without ``?`` to values and `mismatch` is the
    value of ``$MISMATCH``. `label` names the rule in messages.

    Raises:
        PugEvaluationError: when an operation fails or the result is not
            finite, with the same message as a compiled evaluator.
        PugDefinitionError: on reaching an unknown name or a wrong arity.
    """
    arities = {name: len(d.params) for name, d in functions.items()}
    walker = _Walker(functions, params, mismatch, label, arities)
    try:
        value = walker.value(expr, env, ())
    except _Failure as failure:
        what = failure.what
        if failure.where:
            what += f" (in function {' -> '.join(failure.where)})"
        raise evaluation_error(label, what, env, failure.span) from failure.__cause__
    except RecursionError as exc:
        what = "the expression is nested too deeply to interpret"
        raise evaluation_error(label, what, env, expr.span) from exc
    return finish(value, label, env, expr.span)


@record
class _Walker:
    functions: Mapping[str, FunctionDef]
    params: Mapping[str, Value]
    mismatch: float
    label: str
    arities: Mapping[str, int]

    def value(
        self, expr: Expr, env: Mapping[str, Value], where: tuple[str, ...]
    ) -> Any:
        """`where` names the functions being evaluated, innermost last."""
        match expr:
            case Num():
                check_number(expr, self.label)
                return expr.value
            case Sym():
                return expr.name
            case Var():
                if expr.name not in env:
                    raise _Failure(f"?{expr.name} is not bound", expr.span)
                return env[expr.name]
            case Special():
                inside = f"function {where[-1]}" if where else self.label
                value = parameter_value(expr, self.params, inside, not where)
                return self.mismatch if expr.name == MISMATCH else value
            case Call():
                return self._call(expr, env, where)
            case Cond():
                for test, then in expr.clauses:
                    if self.value(test, env, where):
                        return self.value(then, env, where)
                if expr.default is None:
                    return 0.0
                return self.value(expr.default, env, where)
            case If():
                branch = expr.then if self.value(expr.test, env, where) else expr.orelse
                return self.value(branch, env, where)
        raise TypeError(f"not an expression: {expr!r}")

    def _call(
        self, call: Call, env: Mapping[str, Value], where: tuple[str, ...]
    ) -> Any:
        target = resolve_call(call, self.arities, self.label)
        if isinstance(target, int):
            return self._user(call, env, where)
        if target.emit is Emit.LOGIC:
            return self._logic(target, call.args, env, where)
        args = [self.value(arg, env, where) for arg in call.args]
        try:
            return _apply(target, args)
        except Exception as exc:
            what = f"{operation_text(call.op, args)}: {reason(exc, args)}"
            raise _Failure(what, call.span) from exc

    def _user(
        self, call: Call, env: Mapping[str, Value], where: tuple[str, ...]
    ) -> Any:
        definition = self.functions[call.op]
        args = [self.value(arg, env, where) for arg in call.args]
        local = {p.name: a for p, a in zip(definition.params, args, strict=True)}
        inner = (*where, call.op)
        try:
            for name, expr in definition.binds:
                local[name] = self.value(expr, local, inner)
            return self.value(definition.value, local, inner)
        except _Failure as failure:
            # Point at this call: the outermost call site is in the rule itself.
            raise _Failure(failure.what, call.span, (call.op, *failure.where)) from (
                failure.__cause__
            )

    def _logic(
        self,
        builtin: Builtin,
        args: Sequence[Expr],
        env: Mapping[str, Value],
        where: tuple[str, ...],
    ) -> Any:
        if builtin.name == "not":
            return 0.0 if self.value(args[0], env, where) else 1.0
        result: Any = None
        for arg in args:
            result = self.value(arg, env, where)
            if bool(result) == (builtin.name == "or"):
                break
        return result


def _apply(builtin: Builtin, args: list[Any]) -> Any:
    """Apply a builtin other than and/or/not to evaluated arguments."""
    if builtin.emit is Emit.CALL:
        return builtin.impl(*args)
    op = _OPERATORS[builtin.python]
    if builtin.emit is Emit.COMPARE:
        return 1.0 if op(args[0], args[1]) else 0.0
    if builtin.emit is Emit.NEGATE and len(args) == 1:
        return -args[0]
    if builtin.python in _IDENTITIES:
        return reduce(op, args, _IDENTITIES[builtin.python])
    return reduce(op, args)
