"""How an evaluation failure is reported, shared by the compiler and interpreter.

A failed evaluation raises `PugEvaluationError` whose message names the rule
(the label), what failed (an operation with its operand values, an unbound
variable, or a non-finite result) and the bindings; its span points at the
failing part of the rule's own expression. `finish` is the one place that
decides what may leave an evaluator: a finite float or a symbol.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from pugu.errors import PugEvaluationError
from pugu.lang.span import Span
from pugu.lang.syntax import Value

MAX_SHOWN_BINDINGS = 12
"""Bindings listed in a message before the rest are elided."""


def show(value: object) -> str:
    """A value as the language writes it: ``1.5``, ``target``."""
    return repr(value) if isinstance(value, float) else str(value)


def bindings_text(env: Mapping[str, Value]) -> str:
    """``?a = 1.0, ?b = target`` in name order, elided after a dozen."""
    if not env:
        return "no bindings"
    names = sorted(env)
    shown = [f"?{name} = {show(env[name])}" for name in names[:MAX_SHOWN_BINDINGS]]
    if len(names) > MAX_SHOWN_BINDINGS:
        shown.append(f"... ({len(names) - MAX_SHOWN_BINDINGS} more)")
    return ", ".join(shown)


def operation_text(op: str, args: Sequence[object]) -> str:
    """An operation with its operand values: ``(sqrt -1.0)``."""
    return "(" + " ".join([op, *(show(arg) for arg in args)]) + ")"


def reason(exc: BaseException, args: Sequence[object] = ()) -> str:
    """Why a Python operation failed, in the language's words."""
    if isinstance(exc, TypeError):
        if any(isinstance(arg, str) for arg in args):
            return "a symbol where a number is needed"
        return f"bad operand ({exc})"
    if isinstance(exc, ZeroDivisionError):
        return "division by zero"  # Python says "float division by zero"
    return str(exc) or type(exc).__name__


def evaluation_error(
    label: str, what: str, env: Mapping[str, Value], span: Span
) -> PugEvaluationError:
    """The error for a failure `what` (``(sqrt -1.0): math domain error``)."""
    return PugEvaluationError(
        f"in {label}: {what} (bindings: {bindings_text(env)})", span
    )


def finish(value: object, label: str, env: Mapping[str, Value], span: Span) -> Value:
    """What an evaluator returns for `value`: a finite float or a symbol.

    Comparisons already yield 1.0 or 0.0, so a value other than a float or a
    string only arises from non-float bindings; it is converted with `float`.

    Raises:
        PugEvaluationError: for NaN or an infinity, or a value that is not a
            number.
    """
    if isinstance(value, str):
        return value
    try:
        number = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError, OverflowError) as exc:
        raise evaluation_error(
            label, f"the result {show(value)} is not a number ({exc})", env, span
        ) from exc
    if number - number != 0.0:
        raise evaluation_error(
            label, f"the result is {number!r}, not a finite number", env, span
        )
    return number
