"""The one table of operators and math functions a knowledge file may call.

Nothing outside this table (and the functions a knowledge file defines in its
own ``functions`` section) can be called from the language: the compiler
emits code only for names found here, so a file can never reach Python
names such as ``__import__``, ``eval`` or ``open``.

Each `Builtin` has an arity range and a Python implementation; `kind` tells
the compiler how to emit it: an infix operator, a call to the implementation,
or one of the short-circuit forms ``and``/``or``/``not``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from enum import StrEnum
from typing import Any

from pugu.records import record


class Emit(StrEnum):
    """How the compiler writes a builtin into generated Python source."""

    INFIX = "infix"  # a op b op c, folded left
    COMPARE = "compare"  # a op b (exactly two arguments)
    NEGATE = "negate"  # unary minus when given one argument
    CALL = "call"  # impl(a, b, ...)
    LOGIC = "logic"  # and / or / not with short-circuit


@record
class Builtin:
    """An operator or function: name, arity range, emission, implementation."""

    name: str
    min_args: int
    max_args: int | None  # None: any number from min_args
    emit: Emit
    impl: Callable[..., Any]
    python: str = ""  # the Python operator for INFIX, COMPARE and LOGIC
    of_float: Callable[..., Any] | None = None
    """For CALL: a function in C with ``impl(*xs) == float(of_float(*xs))``,
    which generated code calls (in ``float``) instead of `impl`."""

    def accepts(self, count: int) -> bool:
        """Whether `count` arguments fit this builtin's arity."""
        return count >= self.min_args and (
            self.max_args is None or count <= self.max_args
        )

    def arity_text(self) -> str:
        """The arity in words, for messages: ``2``, ``1 or 2``, ``at least 1``."""
        if self.max_args is None:
            return f"at least {self.min_args}"
        if self.max_args == self.min_args:
            return str(self.min_args)
        return f"{self.min_args} to {self.max_args}"


def _sign(x: float) -> float:
    return float((x > 0) - (x < 0))


def _sum(*xs: float) -> float:
    total = xs[0]
    for x in xs[1:]:
        total = total + x
    return total


def _minus(*xs: float) -> float:
    if len(xs) == 1:
        return -xs[0]
    total = xs[0]
    for x in xs[1:]:
        total = total - x
    return total


def _product(*xs: float) -> float:
    total = xs[0]
    for x in xs[1:]:
        total = total * x
    return total


def _divide(*xs: float) -> float:
    total = xs[0]
    for x in xs[1:]:
        total = total / x
    return total


def _floor(x: float) -> float:
    return float(math.floor(x))


def _not(x: Any) -> bool:
    return not x


def _and(*xs: Any) -> Any:
    result: Any = True
    for x in xs:
        result = result and x
    return result


def _or(*xs: Any) -> Any:
    result: Any = False
    for x in xs:
        result = result or x
    return result


def _gaussian(mean: float, sd: float) -> float:
    """A Gaussian's nominal value: its mean (a sampled run draws instead)."""
    if not sd >= 0.0:
        raise ValueError("a negative standard deviation")
    return mean


def _uniform(low: float, high: float) -> float:
    """A uniform distribution's nominal value: its midpoint."""
    if not low <= high:
        raise ValueError("a lower bound above the upper bound")
    return (low + high) / 2.0


def _table(*builtins: Builtin) -> dict[str, Builtin]:
    return {builtin.name: builtin for builtin in builtins}


BUILTINS: dict[str, Builtin] = _table(
    Builtin("+", 1, None, Emit.INFIX, _sum, "+"),
    Builtin("-", 1, None, Emit.NEGATE, _minus, "-"),
    Builtin("*", 1, None, Emit.INFIX, _product, "*"),
    Builtin("/", 2, None, Emit.INFIX, _divide, "/"),
    Builtin("<", 2, 2, Emit.COMPARE, lambda a, b: a < b, "<"),
    Builtin(">", 2, 2, Emit.COMPARE, lambda a, b: a > b, ">"),
    Builtin("<=", 2, 2, Emit.COMPARE, lambda a, b: a <= b, "<="),
    Builtin(">=", 2, 2, Emit.COMPARE, lambda a, b: a >= b, ">="),
    Builtin("=", 2, 2, Emit.COMPARE, lambda a, b: a == b, "=="),
    Builtin("/=", 2, 2, Emit.COMPARE, lambda a, b: a != b, "!="),
    Builtin("and", 1, None, Emit.LOGIC, _and, "and"),
    Builtin("or", 1, None, Emit.LOGIC, _or, "or"),
    Builtin("not", 1, 1, Emit.LOGIC, _not, "not"),
    Builtin("sign", 1, 1, Emit.CALL, _sign),
    Builtin("abs", 1, 1, Emit.CALL, abs),
    Builtin("sqrt", 1, 1, Emit.CALL, math.sqrt),
    Builtin("min", 2, None, Emit.CALL, min),  # min(x) would iterate x
    Builtin("max", 2, None, Emit.CALL, max),
    Builtin("sin", 1, 1, Emit.CALL, math.sin),
    Builtin("cos", 1, 1, Emit.CALL, math.cos),
    Builtin("tan", 1, 1, Emit.CALL, math.tan),
    Builtin("asin", 1, 1, Emit.CALL, math.asin),
    Builtin("acos", 1, 1, Emit.CALL, math.acos),
    Builtin("atan2", 2, 2, Emit.CALL, math.atan2),
    Builtin("degrees", 1, 1, Emit.CALL, math.degrees),
    Builtin("radians", 1, 1, Emit.CALL, math.radians),
    Builtin("exp", 1, 1, Emit.CALL, math.exp),
    Builtin("log", 1, 1, Emit.CALL, math.log),
    Builtin("floor", 1, 1, Emit.CALL, _floor, of_float=math.floor),
    Builtin("gaussian", 2, 2, Emit.CALL, _gaussian),
    Builtin("uniform", 2, 2, Emit.CALL, _uniform),
)
"""Every operator and function the language provides, by name."""

DISTRIBUTIONS = ("gaussian", "uniform")
"""The builtins that name a distribution: ``(gaussian MEAN SD)`` and
``(uniform LOW HIGH)``, allowed only as the whole value of a control or a
change (`pugu.kb.check_scope`); their value is the nominal one, and a
sampled simulation draws from them instead (`pugu.sampling`)."""

SPECIAL_FORMS = ("cond", "if")
"""Forms handled by the builder rather than the table."""
