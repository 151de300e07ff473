"""Compiled code against the reference interpreter on random expression trees."""

from __future__ import annotations

import struct
from collections.abc import Callable

from hypothesis import given, settings
from hypothesis import strategies as st

from pugu.errors import PugEvaluationError
from pugu.expr.builtins import BUILTINS
from pugu.expr.compile import compile_expr
from pugu.expr.interpret import evaluate
from pugu.expr.library import build_library
from pugu.lang.build import build_document
from pugu.lang.reader import read_text
from pugu.lang.span import Source, Span
from pugu.lang.syntax import Call, Cond, Expr, If, Num, Special, Sym, Value, Var

SPAN = Span(Source("<hypothesis>", ""), 1, 1, 1, 2)
PARAMS: dict[str, Value] = {"gain": 90.0, "kind": "rock"}
FUNCTIONS = """
(functions
  ((*dd ?d ?a ?m)
   :value (- (sqrt (max 0.0 (+ (* ?d ?d) (* ?m ?m) (* -2.0 ?d ?m (cos (radians ?a))))))
             ?d))
  ((*da ?d ?a ?m)
   :binds ((?x (- (* ?d (cos (radians ?a))) ?m))
           (?y (* ?d (sin (radians ?a)))))
   :value (wrap-angle (- (degrees (atan2 ?y ?x)) ?a)))
  ((wrap-angle ?x)
   :value (+ ?x (* 360.0 (floor (/ (- 180.0 ?x) 360.0)))))
  ((pick ?x ?y)
   :binds ((?m (max ?x ?y)) (?m (- ?m 1)))
   :value (cond ((> ?m 0) ?m) ((< ?y 0) $kind)))
  ((sq ?x) :value (* ?x ?x)))
"""
LIBRARY = build_library(build_document(read_text(FUNCTIONS)).module.functions, PARAMS)
VARIABLES = ("a", "b", "c", "s", "missing")

# Mostly edge values (signed zeros, extremes, angles), where semantics differ.
edges = st.sampled_from(
    [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 10.0, 180.0, -180.0, 1e308, -1e308, 5e-324]
)
numbers = st.one_of(edges, edges, st.floats(allow_nan=False, allow_infinity=False))
leaves: st.SearchStrategy[Expr] = st.one_of(
    numbers.map(lambda value: Num(value, SPAN)),
    st.sampled_from(VARIABLES).map(lambda name: Var(name, SPAN)),
    st.sampled_from(["target", "rock"]).map(lambda name: Sym(name, SPAN)),
    st.sampled_from(["MISMATCH", "gain", "kind"]).map(lambda n: Special(n, SPAN)),
)


def calls(
    arities: dict[str, tuple[int, int]], children: st.SearchStrategy[Expr]
) -> st.SearchStrategy[Expr]:
    def of(name: str) -> st.SearchStrategy[Expr]:
        low, high = arities[name]
        args = st.lists(children, min_size=low, max_size=high)
        return args.map(lambda items: Call(name, tuple(items), SPAN))

    return st.sampled_from(sorted(arities)).flatmap(of)


BUILTIN_ARITIES = {
    name: (b.min_args, b.max_args if b.max_args is not None else b.min_args + 2)
    for name, b in BUILTINS.items()
}
USER_ARITIES = {name: (n, n) for name, n in LIBRARY.arities.items()}


def extend(children: st.SearchStrategy[Expr]) -> st.SearchStrategy[Expr]:
    clauses = st.lists(st.tuples(children, children), min_size=1, max_size=3)
    cond = st.builds(Cond, clauses.map(tuple), st.none() | children, st.just(SPAN))
    default_only = children.map(lambda default: Cond((), default, SPAN))
    return st.one_of(
        calls(BUILTIN_ARITIES, children),
        calls(USER_ARITIES, children),
        cond,
        default_only,
        st.builds(If, children, children, children, st.just(SPAN)),
    )


expressions = st.recursive(leaves, extend, max_leaves=24)
environments = st.fixed_dictionaries(
    {"a": numbers, "b": numbers, "c": numbers, "s": st.sampled_from(["rock", "t"])}
)


def outcome(run: Callable[[], Value]) -> tuple[str, object]:
    """A value compared bit for bit (so -0.0 differs from 0.0), or the error."""
    try:
        value = run()
    except PugEvaluationError as error:
        return ("error", error.message)
    if isinstance(value, str):
        return ("symbol", value)
    assert type(value) is float
    return ("number", struct.pack("<d", value))


@settings(max_examples=300, deadline=None)
@given(expressions, environments, numbers)
def test_compiled_equals_interpreted(
    expr: Expr, env: dict[str, Value], mismatch: float
) -> None:
    evaluator = compile_expr(expr, LIBRARY, PARAMS, "random rule")
    compiled = outcome(lambda: evaluator(env, mismatch))
    interpreted = outcome(
        lambda: evaluate(
            expr, env, mismatch, LIBRARY.definitions, PARAMS, label="random rule"
        )
    )
    assert compiled == interpreted


@settings(max_examples=300, deadline=None)
@given(expressions, environments)
def test_evaluators_never_return_non_finite_numbers(
    expr: Expr, env: dict[str, Value]
) -> None:
    evaluator = compile_expr(expr, LIBRARY, PARAMS, "random rule")
    kind, value = outcome(lambda: evaluator(env, 0.5))
    if kind == "number":
        assert isinstance(value, bytes)
        number = struct.unpack("<d", value)[0]
        assert number - number == 0.0
