"""A knowledge file can never reach Python: names, symbols and variables stay inert."""

from __future__ import annotations

import io
import keyword
import re
import tokenize

import pytest

from pugu.errors import PugDefinitionError, PugError
from pugu.expr.builtins import BUILTINS
from pugu.expr.compile import compile_expr, expression_source
from pugu.expr.interpret import evaluate
from pugu.expr.library import FunctionLibrary, build_library
from pugu.lang.build import build_document
from pugu.lang.build_terms import build_expr
from pugu.lang.reader import read_text
from pugu.lang.span import Source, Span
from pugu.lang.syntax import Call, Expr, Num, Special, Sym, Value, Var

PARAMS: dict[str, Value] = {"gain": 2.0}
EMPTY = build_library((), PARAMS)
SPAN = Span(Source("<test>", ""), 1, 1, 1, 2)

# Names the compiler's templates and code generator make up, and nothing else.
GENERATED = re.compile(
    r"_(env|mismatch|rule|r|e|E|explain|finish|type|float|[abfl][0-9]+)"
)
KEYWORDS = {"def", "return", "try", "except", "as", "raise", "from"} | {
    "if",
    "else",
    "and",
    "or",
    "not",
    "is",
}


def parse(text: str) -> Expr:
    return build_expr(read_text(text).forms[0])


def library(text: str) -> FunctionLibrary:
    module = build_document(read_text(f"(functions {text})")).module
    return build_library(module.functions, PARAMS)


def compiled(expr: Expr, lib: FunctionLibrary = EMPTY) -> Value:
    return compile_expr(expr, lib, PARAMS, "escape test")({}, 0.0)


@pytest.mark.parametrize(
    "text",
    [
        '(__import__ "os")',
        "(__import__ os)",
        "(__class__ 1)",
        "(eval x)",
        "(exec x)",
        "(open x)",
        "(compile x x x)",
        "(getattr ?x __class__)",
        "(globals)",
        "(vars)",
        "(breakpoint)",
        "(__builtins__ 1)",
        "(print 1)",
        "(_b14 -1)",  # a generated name is not a name the language knows
        "(_rule ?x 1)",
        "(_env)",
        "(os.system ls)",
    ],
)
def test_python_names_are_rejected_before_running(text: str) -> None:
    with pytest.raises(PugError):
        compiled(parse(text))


def test_directly_built_calls_are_checked_too() -> None:
    for name in ("eval", "__import__", "_b0", "type", "float"):
        with pytest.raises(PugDefinitionError, match="unknown function"):
            compiled(Call(name, (Num(1.0, SPAN),), SPAN))


@pytest.mark.parametrize("name", ["abs", "not", "min", "cond", "if", "t", "="])
def test_functions_cannot_shadow_builtins(name: str) -> None:
    with pytest.raises(PugDefinitionError, match="name of a builtin"):
        library(f"(({name} ?x) :value ?x)")


@pytest.mark.parametrize(
    "name", ["print", "len", "eval", "__import__", "open", "_f1", "_env", "_b3"]
)
def test_python_named_user_function_is_only_the_users(name: str) -> None:
    lib = library(f"((other ?x) :value 0) (({name} ?x) :value (* 2 ?x))")
    assert compiled(parse(f"({name} 21)"), lib) == 42.0


def test_user_functions_named_like_generated_names_do_not_collide() -> None:
    lib = library("((_f1) :value 1) ((_f0) :value 2)")
    assert compiled(parse("(+ (* 10 (_f1)) (_f0))"), lib) == 12.0


@pytest.mark.parametrize(
    "text", ["os.system", "__builtins__", "__import__", "exec", "_env", "__class__"]
)
def test_python_looking_symbols_are_inert_strings(text: str) -> None:
    assert compiled(parse(text)) == text
    assert compiled(parse(f"(if 1 {text} 0)")) == text
    assert compiled(parse(f"(= {text} {text})")) == 1.0


@pytest.mark.parametrize(
    "name",
    [
        "'); __import__('os').system('echo'); ('",
        '"]) or __import__("os") or (["',
        "a\nb\\'c",
        "\x00",
        "{body}",
    ],
)
def test_hostile_names_stay_data(name: str) -> None:
    # Not readable from text, but the generated code must still quote them.
    assert compiled(Sym(name, SPAN)) == name
    call = Call("=", (Sym(name, SPAN), Var(name, SPAN)), SPAN)
    source, _ = expression_source(call, EMPTY, PARAMS)
    assert all(GENERATED.fullmatch(n) for n in names_in(source) - KEYWORDS)
    evaluator = compile_expr(Var(name, SPAN), EMPTY, PARAMS, "escape test")
    assert evaluator({name: 5.0}, 0.0) == 5.0
    params: dict[str, Value] = {name: name}
    expr = Special(name, SPAN)
    assert compile_expr(expr, EMPTY, params, "escape test")({}, 0.0) == name


def test_dunder_variables_are_plain_bindings() -> None:
    expr = parse("(+ ?__class__ ?__builtins__)")
    evaluator = compile_expr(expr, EMPTY, PARAMS, "escape test")
    assert evaluator({"__class__": 1.0, "__builtins__": 2.0}, 0.0) == 3.0
    with pytest.raises(PugError, match=r"\?__class__ is not bound"):
        evaluator({}, 0.0)


def test_non_finite_literals_are_rejected() -> None:
    for value in (float("inf"), float("-inf"), float("nan")):
        with pytest.raises(PugDefinitionError, match="not finite"):
            compiled(Num(value, SPAN))
        with pytest.raises(PugDefinitionError, match="not finite"):
            evaluate(Num(value, SPAN), {}, 0.0, {}, PARAMS)
    params: dict[str, Value] = {"big": float("inf")}
    with pytest.raises(PugDefinitionError, match="expected a finite number"):
        compile_expr(Special("big", SPAN), EMPTY, params, "escape test")


SAMPLE = (
    "(cond ((and (> ?b 10) (not (= ?k target))) (*dd ?d ?a $gain))"
    " ((or (< ?b -1) (/= ?b 0)) (min (sqrt (abs ?b)) (- ?b) (* 2 $MISMATCH)))"
    " (t (if (<= ?b 0) os.system (+ 1 (wrap-angle ?b)))))"
)
ROVERISH = (
    "((*dd ?d ?a ?m) :binds ((?c (cos (radians ?a))))"
    " :value (- (sqrt (max 0.0 (+ (* ?d ?d) (* ?m ?m) (* -2.0 ?d ?m ?c)))) ?d))"
    " ((wrap-angle ?x) :value (+ ?x (* 360.0 (floor (/ (- 180.0 ?x) 360.0)))))"
)


def names_in(source: str) -> set[str]:
    tokens = tokenize.generate_tokens(io.StringIO(source).readline)
    found = set()
    for token in tokens:
        if token.type == tokenize.OP:
            assert token.string != ".", "no attribute access"
        if token.type == tokenize.NAME:
            found.add(token.string)
    return found


def test_generated_source_holds_only_generated_identifiers() -> None:
    lib = library(ROVERISH)
    source, namespace = expression_source(parse(SAMPLE), lib, PARAMS)
    names = names_in(source)
    assert names - KEYWORDS
    for name in names - KEYWORDS:
        assert GENERATED.fullmatch(name), name
        assert not keyword.iskeyword(name)
    assert "'os.system'" in source
    assert set(namespace) <= {n for n in names if n.startswith(("_b", "_f"))}
    impls = {id(b.impl) for b in BUILTINS.values()}
    by_generated = {lib.names[name]: f for name, f in lib.compiled.items()}
    for name, value in namespace.items():
        if name.startswith("_b"):
            assert id(value) in impls
        else:
            assert value is by_generated[name]


def test_compiled_functions_hold_only_generated_identifiers() -> None:
    lib = library(ROVERISH)
    for function in lib.compiled.values():
        code = function.__code__
        for name in (*code.co_names, *code.co_varnames):
            assert GENERATED.fullmatch(name), name
        assert function.__globals__["__builtins__"] == {}


def test_evaluator_has_no_python_builtins() -> None:
    evaluator = compile_expr(parse(SAMPLE), library(ROVERISH), PARAMS, "escape test")
    globals_ = evaluator.__globals__
    assert globals_["__builtins__"] == {}
    assert all(GENERATED.fullmatch(name) for name in globals_ if name != "__builtins__")
