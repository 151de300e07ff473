"""Random expressions with extreme bindings: compiled and interpreted alike.

Each expression is read and built from text, compiled, and evaluated with
bindings that include huge, tiny and negative numbers and symbols. The only
exception is a `PugError`, the value is a finite float or a symbol, and
the reference interpreter gives the same value or fails the same way.
"""

from __future__ import annotations

import math
from collections.abc import Callable

from hypothesis import given
from hypothesis import strategies as st

from fuzz.strategies import examples
from pugu.errors import PugError, PugEvaluationError
from pugu.expr.compile import compile_expr
from pugu.expr.interpret import evaluate
from pugu.expr.library import build_library
from pugu.lang.build_terms import build_expr
from pugu.lang.reader import read_text

LIBRARY = build_library([], {})
NAMES = ("a", "b", "s")
OPERATORS: tuple[str, ...] = (
    "+",
    "-",
    "*",
    "/",
    "<",
    ">",
    "=",
    "and",
    "or",
    "not",
    "sign",
    "abs",
)
OPERATORS += ("sqrt", "min", "max", "sin", "cos", "tan", "asin", "acos", "atan2")
OPERATORS += ("degrees", "radians", "exp", "log", "floor", "if", "cond")
NUMBERS = ("0", "1", "-1", "0.5", "1e308", "-1e308", "5e-324", "1e-300", "90")

LEAVES = st.one_of(
    st.sampled_from(NUMBERS), st.sampled_from([f"?{n}" for n in NAMES]), st.just("t")
)
EXPRESSIONS = st.recursive(
    LEAVES,
    lambda inner: st.builds(
        lambda op, args: f"({op} {' '.join(args)})",
        st.sampled_from(OPERATORS),
        st.lists(inner, min_size=0, max_size=3),
    ),
    max_leaves=12,
)
BINDING = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False),
    st.sampled_from((0.0, -0.0, 1e308, -1e308, 5e-324)),
    st.sampled_from(("target", "nan", "inf")),
)


def _outcome(function: Callable[[], object]) -> tuple[str, object]:
    try:
        return ("value", function())
    except PugEvaluationError:
        return ("error", None)


@examples(1000)
@given(text=EXPRESSIONS, a=BINDING, b=BINDING, s=BINDING)
def test_expressions_evaluate_to_finite_values_or_pug_errors(
    text: str, a: float | str, b: float | str, s: float | str
) -> None:
    env = {"a": a, "b": b, "s": s}
    try:
        expr = build_expr(read_text(text).forms[0])
        evaluator = compile_expr(expr, LIBRARY, {}, "fuzzed")
    except PugError:
        return
    compiled = _outcome(lambda: evaluator(env, 0.0))
    interpreted = _outcome(
        lambda: evaluate(expr, env, 0.0, LIBRARY.definitions, {}, label="fuzzed")
    )
    assert compiled == interpreted
    kind, value = compiled
    if kind == "value":
        assert isinstance(value, str) or math.isfinite(float(value))  # type: ignore[arg-type]
