"""The compiler and interpreter on tables of (source, bindings, expected)."""

from __future__ import annotations

import cmath
import math

import pytest

from pugu.domains import DOMAINS_DIR
from pugu.errors import PugDefinitionError, PugEvaluationError, PugResourceError
from pugu.expr.builtins import BUILTINS
from pugu.expr.codegen import define
from pugu.expr.compile import compile_expr
from pugu.expr.interpret import evaluate
from pugu.expr.library import FunctionLibrary, build_library
from pugu.lang.build import build_document
from pugu.lang.build_terms import build_expr
from pugu.lang.reader import read_file, read_text
from pugu.lang.span import Source, Span
from pugu.lang.syntax import (
    ConceptDef,
    Expr,
    Module,
    MotiveDef,
    ProcessDef,
    SkillDef,
    Value,
)

PARAMS: dict[str, Value] = {"gain": 90.0, "kind": "rock"}
MISMATCH = 0.25
LABEL = "concept test :veracity"
EMPTY = build_library((), PARAMS)


def parse(text: str) -> Expr:
    return build_expr(read_text(text).forms[0])


def library(text: str, params: dict[str, Value] = PARAMS) -> FunctionLibrary:
    module = build_document(read_text(f"(functions {text})")).module
    return build_library(module.functions, params)


def run_both(text: str, env: dict[str, Value], lib: FunctionLibrary = EMPTY) -> Value:
    """Evaluate compiled and interpreted; insist they agree exactly."""
    expr = parse(text)
    compiled = compile_expr(expr, lib, PARAMS, LABEL)(env, MISMATCH)
    interpreted = evaluate(expr, env, MISMATCH, lib.definitions, PARAMS, label=LABEL)
    assert type(compiled) is type(interpreted)
    assert repr(compiled) == repr(interpreted)
    return compiled


VALUES: list[tuple[str, dict[str, Value], Value]] = [
    ("1.5", {}, 1.5),
    ("-2", {}, -2.0),
    ("target", {}, "target"),
    ("t", {}, "t"),
    ("?x", {"x": 3.0}, 3.0),
    ("?s", {"s": "rock"}, "rock"),
    ("$MISMATCH", {}, MISMATCH),
    ("$gain", {}, 90.0),
    ("$kind", {}, "rock"),
    ("(+ 1 2 3)", {}, 6.0),
    ("(+ 4)", {}, 4.0),
    ("(+ ?x -0.0)", {"x": -0.0}, -0.0),
    ("(- 5)", {}, -5.0),
    ("(- 0)", {}, -0.0),
    ("(- 0 0)", {}, 0.0),
    ("(* -0.0)", {}, -0.0),
    ("(- 10 3 2)", {}, 5.0),
    ("(* 2 3 4)", {}, 24.0),
    ("(* 7)", {}, 7.0),
    ("(/ 12 3 2)", {}, 2.0),
    ("(/ 1 4)", {}, 0.25),
    ("(< 1 2)", {}, 1.0),
    ("(< 2 1)", {}, 0.0),
    ("(> 2 1)", {}, 1.0),
    ("(<= 2 2)", {}, 1.0),
    ("(>= 1 2)", {}, 0.0),
    ("(= 1 1.0)", {}, 1.0),
    ("(= ?s rock)", {"s": "rock"}, 1.0),
    ("(= target 1)", {}, 0.0),
    ("(/= 1 2)", {}, 1.0),
    ("(and 1 2)", {}, 2.0),
    ("(and 0 (/ 1 0))", {}, 0.0),
    ("(and 3)", {}, 3.0),
    ("(or 0 3)", {}, 3.0),
    ("(or 2 (/ 1 0))", {}, 2.0),
    ("(or 0 0)", {}, 0.0),
    ("(or 0 target)", {}, "target"),
    ("(not 0)", {}, 1.0),
    ("(not 5)", {}, 0.0),
    ("(not target)", {}, 0.0),
    ("(not (< 2 1))", {}, 1.0),
    ("(sign -3)", {}, -1.0),
    ("(sign 0)", {}, 0.0),
    ("(sign 2.5)", {}, 1.0),
    ("(abs -2)", {}, 2.0),
    ("(sqrt 16)", {}, 4.0),
    ("(min 3 1 2)", {}, 1.0),
    ("(max 3 1 2)", {}, 3.0),
    ("(min rock target)", {}, "rock"),
    ("(sin 0.5)", {}, math.sin(0.5)),
    ("(cos 0.5)", {}, math.cos(0.5)),
    ("(tan 0.5)", {}, math.tan(0.5)),
    ("(asin 0.5)", {}, math.asin(0.5)),
    ("(acos 0.5)", {}, math.acos(0.5)),
    ("(atan2 1 -1)", {}, math.atan2(1.0, -1.0)),
    ("(degrees 1)", {}, math.degrees(1.0)),
    ("(radians 90)", {}, math.pi / 2),
    ("(exp 1)", {}, math.e),
    ("(log 10)", {}, math.log(10.0)),
    ("(floor -2.5)", {}, -3.0),
    ("(floor 2.5)", {}, 2.0),
    ("(gaussian (* 2 ?x) 0.5)", {"x": 1.5}, 3.0),  # the nominal value: the mean
    ("(uniform 1 ?x)", {"x": 2.0}, 1.5),  # the midpoint
    ("(* 1.0 ?a $MISMATCH)", {"a": 8.0}, 2.0),
]

CONDITIONALS: list[tuple[str, dict[str, Value], Value]] = [
    ("(cond ((> ?b 10) 0) ((= ?b 0) 1) (t 2))", {"b": 11.0}, 0.0),
    ("(cond ((> ?b 10) 0) ((= ?b 0) 1) (t 2))", {"b": 0.0}, 1.0),
    ("(cond ((> ?b 10) 0) ((= ?b 0) 1) (t 2))", {"b": 5.0}, 2.0),
    ("(cond ((> ?b 10) 0))", {"b": 5.0}, 0.0),  # no true clause, no default
    ("(cond ((> ?b 10) 7))", {"b": 50.0}, 7.0),
    ("(cond (t 3))", {}, 3.0),
    ("(cond (?b 4) (t 5))", {"b": 0.0}, 5.0),
    ("(cond ((and (> ?b 1) (< ?b 3)) in) (t out))", {"b": 2.0}, "in"),
    ("(cond ((or (< ?b 1) (not (< ?b 3))) out) (t in))", {"b": 2.0}, "in"),
    ("(cond (0 (/ 1 0)) (t 1))", {}, 1.0),  # untaken values are not evaluated
    ("(if (< 1 2) yes no)", {}, "yes"),
    ("(if (< 2 1) yes no)", {}, "no"),
    ("(if 1 2 (/ 1 0))", {}, 2.0),
    ("(if ?s (+ 1 (if 0 5 6)) 0)", {"s": "rock"}, 7.0),
    ("(+ 1 (cond ((< ?b 0) -1) (t (* 2 ?b))))", {"b": 3.0}, 7.0),
]


@pytest.mark.parametrize(("text", "env", "expected"), VALUES + CONDITIONALS)
def test_value_table(text: str, env: dict[str, Value], expected: Value) -> None:
    result = run_both(text, env)
    assert type(result) is type(expected)
    if isinstance(expected, str):
        assert result == expected
    else:
        assert result == pytest.approx(expected, rel=1e-15, abs=0.0)
        assert math.copysign(1.0, result) == math.copysign(1.0, expected)  # type: ignore[arg-type]


def test_table_covers_every_builtin() -> None:
    used = {parse(text).op for text, _, _ in VALUES if text.startswith("(")}  # type: ignore[union-attr]
    assert set(BUILTINS) <= used


def test_negative_zero_is_kept() -> None:
    assert math.copysign(1.0, run_both("(+ ?x)", {"x": -0.0})) == -1.0  # type: ignore[arg-type]


def _outcome(run: object) -> str:
    """The value's type and repr, or the evaluation error's message."""
    try:
        value = run()  # type: ignore[operator]
    except PugEvaluationError as error:
        return f"error: {error.message}"
    return f"{type(value).__name__} {value!r}"


@pytest.mark.parametrize(
    "text",
    [
        "(* ?s ?n)",
        "(* ?s (abs ?n))",
        "(+ ?s ?s)",
        "(+ ?n ?n 1)",
        "(* ?n ?n 3)",
        "(+ (* ?n ?n) 1)",
        "(+ (abs ?n) 1)",
        "(* (- ?n) 2)",
        "(+ (max ?n 1) 1)",
        "(+ (< ?n 1) ?n)",
        "(* (sqrt 4) ?s)",
        "(+ (- ?n 1.5) ?n)",
        "(* (- 0.5 ?n) ?s)",
        "(+ (- (sqrt 4)) ?n)",
        "(* (abs 2.5) ?s)",
        "(+ (min 1.0 2.0) ?n)",
        "(+ (max ?n 2.0) ?n)",
    ],
)
@pytest.mark.parametrize(
    "env",
    [
        {"s": "ab", "n": 3},
        {"s": "ab", "n": True},
        {"s": "ab", "n": 2**53 + 1},
        {"s": "ab", "n": -0.0},
        {"s": "ab", "n": 2.5},
    ],
    ids=["int", "bool", "big int", "negative zero", "float"],
)
def test_values_outside_the_language_evaluate_as_interpreted(
    text: str, env: dict[str, Value]
) -> None:
    """Ints and bools (which the Python API lets through) fold as the interpreter."""
    expr = parse(text)
    compiled = _outcome(lambda: compile_expr(expr, EMPTY, PARAMS, LABEL)(env, 0.0))
    interpreted = _outcome(
        lambda: evaluate(expr, env, 0.0, EMPTY.definitions, PARAMS, label=LABEL)
    )
    assert compiled == interpreted


def test_evaluator_is_reusable_across_bindings() -> None:
    evaluator = compile_expr(parse("(* ?x ?y)"), EMPTY, PARAMS, LABEL)
    assert [evaluator({"x": x, "y": 2.0}, 0.0) for x in (1.0, 2.0, 3.0)] == [
        2.0,
        4.0,
        6.0,
    ]


ERRORS: list[tuple[str, dict[str, Value], str]] = [
    ("(/ 1 0)", {}, "(/ 1.0 0.0): division by zero"),
    ("(/ ?x (- ?x ?x))", {"x": 2.0}, "division by zero"),
    ("(sqrt -1)", {}, "(sqrt -1.0): math domain error"),
    ("(asin 1.1)", {}, "(asin 1.1): math domain error"),
    ("(log 0)", {}, "math domain error"),
    ("(exp 1000)", {}, "(exp 1000.0): math range error"),
    ("(floor (* 1e308 10))", {}, "(floor inf)"),
    ("(+ target 1)", {}, "(+ target 1.0): a symbol where a number is needed"),
    ("(+ target target)", {}, "a symbol where a number is needed"),
    ("(+ ?s)", {"s": "rock"}, "a symbol where a number is needed"),
    ("(* ?s 2)", {"s": "rock"}, "a symbol where a number is needed"),
    ("(- target)", {}, "a symbol where a number is needed"),
    ("(< target 1)", {}, "a symbol where a number is needed"),
    ("(max target 1)", {}, "a symbol where a number is needed"),
    ("(sqrt ?s)", {"s": "rock"}, "a symbol where a number is needed"),
    ("?missing", {"x": 1.0}, "?missing is not bound"),
    ("(* 1e308 10)", {}, "the result is inf, not a finite number"),
    ("(- (* 1e308 10))", {}, "the result is -inf, not a finite number"),
    ("(- (* 1e308 10) (* 1e308 10))", {}, "the result is nan, not a finite number"),
    ("(* 0 (exp 710))", {}, "math range error"),
]


@pytest.mark.parametrize(("text", "env", "fragment"), ERRORS)
def test_evaluation_errors(text: str, env: dict[str, Value], fragment: str) -> None:
    expr = parse(text)
    evaluator = compile_expr(expr, EMPTY, PARAMS, LABEL)
    with pytest.raises(PugEvaluationError) as compiled:
        evaluator(env, MISMATCH)
    with pytest.raises(PugEvaluationError) as interpreted:
        evaluate(expr, env, MISMATCH, {}, PARAMS, label=LABEL)
    message = compiled.value.message
    assert message == interpreted.value.message
    assert message.startswith(f"in {LABEL}: ")
    assert fragment in message
    shown = ", ".join(f"?{k} = {show(v)}" for k, v in sorted(env.items()))
    assert message.endswith(f"(bindings: {shown or 'no bindings'})")


def show(value: Value) -> str:
    return value if isinstance(value, str) else repr(value)


def test_error_points_at_the_failing_operation() -> None:
    expr = parse("(+ 1\n   (sqrt ?x))")
    with pytest.raises(PugEvaluationError) as caught:
        compile_expr(expr, EMPTY, PARAMS, LABEL)({"x": -4.0}, 0.0)
    span = caught.value.span
    assert span is not None
    assert (span.line, span.col) == (2, 4)
    assert "?x = -4.0" in caught.value.message
    assert "^^^^^^^^^" in caught.value.render()


def test_error_inside_a_function_points_at_the_call() -> None:
    lib = library("((half ?x) :value (/ ?x 0)) ((outer ?y) :value (half ?y))")
    expr = parse("(+ 1 (outer ?a))")
    with pytest.raises(PugEvaluationError) as caught:
        compile_expr(expr, lib, PARAMS, LABEL)({"a": 2.0}, 0.0)
    assert caught.value.span is not None
    assert caught.value.span.col == 6
    assert "(in function outer -> half)" in caught.value.message
    assert "(/ 2.0 0.0): division by zero" in caught.value.message


DEFINITION_ERRORS: list[tuple[str, str]] = [
    ("(foo 1)", "unknown function 'foo': expected one of the builtins or a "),
    ("(sqrt 1 2)", "sqrt takes 1 argument, found 2"),
    ("(atan2 1)", "atan2 takes 2 arguments, found 1"),
    ("(< 1 2 3)", "< takes 2 arguments, found 3"),
    ("(min 1)", "min takes at least 2 arguments, found 1"),
    ("(/ 1)", "/ takes at least 2 arguments, found 1"),
    ("(not)", "not takes 1 argument, found 0"),
    ("$nope", "unknown parameter $nope"),
    ("(+ 1 (cond ((< 1 2) (bar))))", "unknown function 'bar'"),
]


@pytest.mark.parametrize(("text", "fragment"), DEFINITION_ERRORS)
def test_definition_errors_at_compile_time(text: str, fragment: str) -> None:
    with pytest.raises(PugDefinitionError) as caught:
        compile_expr(parse(text), EMPTY, PARAMS, LABEL)
    assert fragment in caught.value.message
    assert caught.value.message.startswith(f"in {LABEL}: ")
    assert caught.value.span is not None


def test_user_function_arity_is_checked() -> None:
    lib = library("((sq ?x) :value (* ?x ?x))")
    with pytest.raises(PugDefinitionError, match="sq takes 1 argument, found 2"):
        compile_expr(parse("(sq 1 2)"), lib, PARAMS, LABEL)


def test_nesting_limit() -> None:
    deep = "(+ 1 " * 101 + "1" + ")" * 101
    with pytest.raises(PugResourceError, match="nested deeper than the limit"):
        compile_expr(parse(deep), EMPTY, PARAMS, LABEL)
    ok = "(+ 1 " * 99 + "1" + ")" * 99
    assert compile_expr(parse(ok), EMPTY, PARAMS, LABEL)({}, 0.0) == 100.0


def test_too_wide_for_cpython_is_a_resource_error() -> None:
    wide = "(+" + " ?x" * 20_000 + ")"
    with pytest.raises(PugResourceError, match="too large for the compiler"):
        compile_expr(parse(wide), EMPTY, PARAMS, LABEL)


LIBRARY_ERRORS: list[tuple[str, str]] = [
    ("((abs ?x) :value ?x)", "function abs has the name of a builtin"),
    ("((cond ?x) :value ?x)", "function cond has the name of a builtin"),
    ("((if ?x) :value ?x)", "function if has the name of a builtin"),
    ("((t) :value 1)", "function t has the name of a builtin"),
    ("((not ?x) :value ?x)", "function not has the name of a builtin"),
    ("((+ ?x) :value ?x)", "function + has the name of a builtin"),
    ("((f ?x) :value ?x) ((f ?y) :value ?y)", "duplicate function f (first at "),
    ("((f ?x) :value (g ?x))", "in function f: unknown function 'g'"),
    ("((f ?x) :value (sqrt ?x ?x))", "in function f: sqrt takes 1 argument, found 2"),
    ("((g ?x ?y) :value ?x) ((f ?x) :value (g ?x))", "g takes 2 arguments, found 1"),
    ("((f ?x) :value (f ?x))", "in function f: recursion f -> f: expected "),
    (
        "((f ?x) :value (g ?x)) ((g ?x) :value (h ?x)) ((h ?x) :value (f ?x))",
        "in function h: recursion f -> g -> h -> f",
    ),
    ("((f ?x) :value ?y)", "in function f: unbound variable ?y: expected one of ?x"),
    ("((f) :value ?y)", "unbound variable ?y: expected no variables"),
    (
        "((f ?x) :binds ((?a (+ ?b 1)) (?b 2)) :value ?a)",
        "unbound variable ?b: expected one of ?x (its parameters and earlier",
    ),
    ("((f ?x) :value (* ?x $MISMATCH))", "in function f: $MISMATCH is not available"),
    ("((f ?x) :value (* ?x $nope))", "in function f: unknown parameter $nope"),
]


@pytest.mark.parametrize(("text", "fragment"), LIBRARY_ERRORS)
def test_library_errors(text: str, fragment: str) -> None:
    with pytest.raises(PugDefinitionError) as caught:
        library(text)
    assert fragment in caught.value.message
    assert caught.value.span is not None


def test_recursion_error_points_at_the_closing_call() -> None:
    with pytest.raises(PugDefinitionError) as caught:
        library("((f ?x)\n :value (+ 1 (g ?x)))\n((g ?x)\n :value (f ?x))")
    assert caught.value.span is not None
    assert (caught.value.span.line, caught.value.span.col) == (4, 9)


def test_call_chain_limit() -> None:
    chain = " ".join(f"((f{i} ?x) :value (f{i + 1} ?x))" for i in range(101))
    with pytest.raises(PugResourceError, match="over the limit of 100"):
        library(chain + " ((f101 ?x) :value ?x)")


def test_function_binds_in_order_and_shadowing() -> None:
    lib = library(
        "((f ?x) :binds ((?y (* ?x 2)) (?y (+ ?y 1)) (?x (* ?y 10))) :value ?x)"
    )
    assert run_both("(f 3)", {}, lib) == 70.0


def test_functions_use_parameters_and_return_symbols() -> None:
    lib = library(
        "((gain ?x) :value (* $gain ?x)) ((kind ?x) :value (if (> ?x 0) $kind none))"
    )
    assert run_both("(gain 2)", {}, lib) == 180.0
    assert run_both("(kind 1)", {}, lib) == "rock"
    assert run_both("(kind -1)", {}, lib) == "none"


def test_function_calls_another_defined_later() -> None:
    lib = library("((f ?x) :value (+ (g ?x) 1)) ((g ?x) :value (* ?x ?x))")
    assert run_both("(f 3)", {}, lib) == 10.0


def rover() -> tuple[Module, FunctionLibrary, dict[str, Value]]:
    module = build_document(read_file(DOMAINS_DIR / "rover" / "rover.pug")).module
    params = {p.name: p.value for p in module.parameters}
    return module, build_library(module.functions, params), params


def wrap(angle: float) -> float:
    """Into (-180, 180], written differently from the rover's wrap-angle."""
    return -((180.0 - angle) % 360.0 - 180.0)


def bearing_change(d: float, a: float, m: float) -> float:
    moved = cmath.rect(d, math.radians(a)) - m
    return wrap(math.degrees(cmath.phase(moved)) - a)


def rover_call(name: str, *args: float) -> Value:
    module, lib, params = rover()
    text = f"({name} {' '.join(repr(a) for a in args)})"
    expr = parse(text)
    compiled = compile_expr(expr, lib, params, "process test :changes")({}, 0.0)
    interpreted = evaluate(expr, {}, 0.0, lib.definitions, params)
    assert compiled == interpreted
    return compiled


@pytest.mark.parametrize(
    ("d", "a", "m", "expected"),
    [
        (3.0, 60.0, 0.5, math.sqrt(9 + 0.25 - 3 * 0.5 * 2 * math.cos(math.pi / 3)) - 3),
        (2.0, 0.0, 0.5, -0.5),
        (2.0, 180.0, 0.5, 0.5),
        (1.0, 90.0, 0.0, 0.0),
        (0.5, 0.0, 0.5, -0.5),
        (4.0, -30.0, 1.0, abs(complex(4 * math.cos(math.pi / 6) - 1, -2.0)) - 4),
    ],
)
def test_rover_distance_change(d: float, a: float, m: float, expected: float) -> None:
    assert rover_call("*dd", d, a, m) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(
    ("d", "a", "m"),
    [(3.0, 60.0, 0.5), (2.0, 170.0, 1.0), (5.0, -120.0, 0.3), (1.0, 10.0, 3.0)],
)
def test_rover_bearing_change(d: float, a: float, m: float) -> None:
    assert rover_call("*da", d, a, m) == pytest.approx(
        bearing_change(d, a, m), abs=1e-9
    )


@pytest.mark.parametrize(
    ("angle", "expected"),
    [(0.0, 0.0), (190.0, -170.0), (-190.0, 170.0), (180.0, 180.0), (-180.0, 180.0)]
    + [(540.0, 180.0), (359.0, -1.0), (-725.0, -5.0), (45.5, 45.5)],
)
def test_rover_wrap_angle(angle: float, expected: float) -> None:
    assert rover_call("wrap-angle", angle) == pytest.approx(expected, abs=1e-12)
    assert wrap(angle) == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize(
    ("distance", "expected"),
    [(7.0, 0.45), (1.5, 1.0), (20.0, 0.0), (11.5, 0.0), (2.5, 0.9)],
)
def test_rover_robot_at_veracity(distance: float, expected: float) -> None:
    module, lib, params = rover()
    concept = next(c for c in module.concepts if c.name == "robot-at")
    env: dict[str, Value] = {"r": "r1", "o": "o1", "d": distance, "rr": 0.5, "or": 1.0}
    for name, expr in concept.binds:
        env[name] = compile_expr(expr, lib, params, "concept robot-at :binds")(env, 0)
    assert concept.veracity is not None
    veracity = compile_expr(concept.veracity, lib, params, "concept robot-at")
    assert veracity(env, 0.0) == pytest.approx(expected, abs=1e-12)


def test_every_rover_expression_compiles() -> None:
    module, lib, params = rover()
    rules: list[ConceptDef | SkillDef | MotiveDef | ProcessDef] = [
        *module.concepts,
        *module.skills,
        *module.motives,
        *module.processes,
    ]
    exprs: list[Expr] = []
    for rule in rules:
        exprs.extend(expr for _, expr in rule.binds)
        exprs.extend(rule.tests)
    exprs.extend(c.veracity for c in module.concepts if c.veracity is not None)
    exprs.extend(m.function for m in module.motives)
    updates = [u for s in module.skills for u in s.control]
    updates += [u for p in module.processes for u in p.changes]
    exprs.extend(expr for update in updates for _, expr in update.values)
    assert len(exprs) > 30
    for expr in exprs:
        compile_expr(expr, lib, params, "rover")


def test_a_source_too_large_is_reported_by_its_label_without_a_hash() -> None:
    """Generated code is registered under ``<pugu LABEL HASH>``; messages keep
    naming it ``<pugu LABEL>``, so they stay what they were."""
    lines = [f"{'    ' * (depth + 1)}for _ in ():\n" for depth in range(25)]
    source = "def _f():\n" + "".join(lines) + f"{'    ' * 26}pass\n"
    text = "(big)"
    span = Span(Source("<test>", text), 1, 1, 1, len(text) + 1)
    with pytest.raises(PugResourceError) as raised:
        define(source, {}, "concept big (whole)", span)
    message = str(raised.value)
    assert "statically nested blocks (<pugu concept big (whole)>, line" in message
