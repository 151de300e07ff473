"""The loop over columns (`pugu.fast.columns`): the same plans and states as the loop.

A type with `pugu.fast.simulation.WIDE` entities or more runs its rules on
columns when no trace records every step. Here every result is compared,
by ``repr`` (which tells ``-0.0`` from ``0.0``), with the scalar loop (the
threshold raised out of reach) and with the reference (the fast tier
declining): plans with their final states, untraced simulations with
every state, and random knowledge on random scenes whose types are made
wide by lowering the threshold. The column expression writer is checked
against the scalar one, value by value, on random expressions.
"""

from __future__ import annotations

import copy
import dataclasses
import os
import pickle
import random
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from fuzz.harness import general_path
from helpers import compiled, knowledge, reference_or_error
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pugu.domains import DOMAINS_DIR
from pugu.expr.codegen import SourceWriter
from pugu.fast import columnmath
from pugu.fast import simulation as fast_simulation
from pugu.fast.columnexpr import ArrayWriter, NotColumnar
from pugu.fast.ruleruntime import HELPERS
from pugu.inference import infer
from pugu.kb.load import Problem, load_problem
from pugu.lang.span import Source, Span
from pugu.lang.syntax import Call, Cond, ControlSpec, Expr, If, Num, Var
from pugu.mind.beliefs import Percept
from pugu.mind.deferred import Deferred
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.state import Percepts
from pugu.processing import initial_percepts
from pugu.settings import Settings
from pugu.simulation import _steps, simulate
from pugu.task import plan_task
from pugu.trace.events import TraceLevel
from pugu.trace.tracer import ListTracer

ROVER = DOMAINS_DIR / "rover" / "rover.pug"

SCENE = """
(scenario wide
  :knowledge ("{rover}")
  :percepts ((robot ^id R1 ^radius 0.15)
             (object ^id O1 ^type obstacle ^distance 2.9 ^angle 3.0 ^radius 0.4)
             (object ^id O2 ^type obstacle ^distance 5.1 ^angle -4.0 ^radius 0.3)
             (object ^id O3 ^type target ^distance 7.5 ^angle 1.0 ^radius 0.4)
             {rocks})
  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0))
             (sensor ^grip-rate (-1.0 1.0)))
  :goals ((robot-at ^id (R1 O3))))
"""


def _scene(folder: Path, rocks: int, seed: int, near: bool = False) -> Problem:
    """The obstacle scene with `rocks` more objects (near ones are obstacles)."""
    rng = random.Random(seed)
    made = []
    for index in range(rocks):
        kind = "obstacle" if near and index % 3 == 0 else "rock"
        distance = rng.uniform(2.0, 9.0) if near else rng.uniform(15.0, 40.0)
        angle = rng.uniform(-180.0, 180.0)
        made.append(
            f"(object ^id P{index:03d} ^type {kind} ^distance {distance!r} "
            f"^angle {angle!r} ^radius 0.2)"
        )
    path = folder / f"wide-{rocks}-{seed}.pug"
    path.write_text(
        SCENE.format(rover=ROVER.resolve(), rocks="\n             ".join(made)),
        encoding="utf-8",
    )
    return load_problem(path)


def _plan(
    problem: Problem, traced: bool = False, level: TraceLevel = TraceLevel.ALL
) -> str:
    """The plan result (final states included) and, traced, the trace, as text."""
    tracer = ListTracer(level) if traced else None
    result = reference_or_error(plan_task, problem, tracer)
    if not hasattr(result, "plans"):
        return repr(result)
    plans = [
        [
            (m.intentions, m.steps, m.utility, m.final, m.negative)
            for m in p.motion_plans
        ]
        for p in result.plans
    ]
    stats = dataclasses.replace(result.stats, seconds=0.0)
    events = repr(tracer.events) if tracer is not None else ""
    return repr((result.status, plans, stats)) + events


@pytest.fixture
def column_runs(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """How many runs went through the loop over columns."""
    runs: list[int] = []
    real = fast_simulation._in_context

    def counted(cycles: Any) -> Any:
        runs.append(1)
        return real(cycles)

    monkeypatch.setattr(fast_simulation, "_in_context", counted)
    return runs


def _scalar(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(fast_simulation, "WIDE", 10**9)


@pytest.mark.parametrize(("rocks", "seed", "near"), [(70, 1, False), (90, 2, True)])
def test_wide_scenes_plan_alike_on_columns_the_loop_and_the_reference(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    column_runs: list[int],
    rocks: int,
    seed: int,
    near: bool,
) -> None:
    problem = _scene(tmp_path, rocks, seed, near)
    on_columns = _plan(problem)
    summaries = _plan(problem, traced=True, level=TraceLevel.SIM)  # on columns too
    assert column_runs, "the scene did not run on columns"
    assert on_columns.startswith("(<PlanStatus.SOLVED")
    with general_path():
        assert _plan(problem) == on_columns
    _scalar(monkeypatch)
    assert _plan(problem) == on_columns
    assert _plan(problem, traced=True, level=TraceLevel.SIM) == summaries
    assert _plan(problem, traced=True).startswith(on_columns)  # every state: the loop


def test_a_state_made_on_columns_pickles_as_the_state_it_stands_for(
    tmp_path: Path, column_runs: list[int]
) -> None:
    problem = _scene(tmp_path, 70, 4)
    result = plan_task(problem)
    assert column_runs and result.plans
    final = result.plans[0].motion_plans[0].final
    assert isinstance(final.beliefs.tables, Deferred)  # made on columns
    again = pickle.loads(pickle.dumps(final))
    assert again == final and copy.deepcopy(final) == final
    assert dict(again.beliefs.tables) == dict(final.beliefs.tables)
    assert repr(again.percepts) == repr(final.percepts)


def _states(problem: Problem, start: Percepts, intentions: list[Intention]) -> str:
    """Every untraced step (states made whole) and the summary, as text."""
    skill = problem.kb.skill(intentions[0].skill)
    target = Target(("none", ()), False)
    if skill is not None:
        target = target_of(skill, intentions[0].args)

    def run() -> Any:
        steps = list(
            _steps(problem, start, intentions, target, frozenset(), record=False)
        )
        shown = [
            (s.index, s.utilities, s.active, dict(s.state.percepts.tables), _beliefs(s))
            for s in steps
        ]
        return shown, simulate(problem, start, intentions, target)

    return repr(reference_or_error(run))


def _beliefs(step: Any) -> dict[str, Any]:
    return {name: dict(table) for name, table in step.state.beliefs.tables.items()}


def test_untraced_simulations_keep_every_state_alike(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, column_runs: list[int]
) -> None:
    problem = _scene(tmp_path, 80, 3, near=True)
    start = infer(problem.kb, initial_percepts(problem), problem.settings).percepts
    runs = [
        [Intention("move-to", ("R1", "O3"))],
        [Intention("move-to", ("R1", "O3")), Intention("avoid-on-left", ("R1", "O1"))],
        [Intention("turn-to-oblique", ("R1", "P004"))],
    ]
    on_columns = [_states(problem, start, r) for r in runs]
    assert column_runs
    with general_path():
        assert [_states(problem, start, r) for r in runs] == on_columns
    _scalar(monkeypatch)
    assert [_states(problem, start, r) for r in runs] == on_columns


# ---------------------------------------------------------------- random knowledge

wide_values = st.sampled_from(
    [0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 3.0, 10.0, 1e308, -2.5, 1e-320, 7.25]
)


@st.composite
def wide_scenes(draw: st.DrawFn) -> Percepts:
    """Blobs and links whose every entity has the same attributes (columns)."""
    made: list[Percept] = []
    tagged = draw(st.booleans())
    for index in range(draw(st.integers(2, 5))):
        attrs: dict[str, Any] = {"x": draw(wide_values), "y": draw(wide_values)}
        if tagged:
            attrs["tag"] = draw(st.sampled_from(["red", "blue"]))
        made.append(Percept.make("blob", f"B{index + 1}", attrs))
    for index in range(draw(st.integers(2, 4))):
        ends = st.sampled_from(["B1", "B2", "L1"])
        attrs = {"from": draw(ends), "to": draw(ends), "w": draw(wide_values)}
        made.append(Percept.make("link", f"L{index + 1}", attrs))
    return Percepts.of(made)


def _random_problem(source: str, controlled: str) -> Problem:
    tick = "((tick) :elements ((blob ^id ?b ^x ?x)) :changes ((blob ^id ?b ^x 0.5)))"
    if "(processes " in source:
        source = source.replace("(processes ", f"(processes {tick} ", 1)
    else:
        source += f"\n(processes {tick})"
    kb = compiled(source)
    kind, attr = controlled.split(".")
    controls = (ControlSpec(kind, attr, -5.0, 5.0, None),)  # type: ignore[arg-type]
    chosen = Settings(satisfaction_threshold=0.5, step_limit=10)
    return Problem("random", kb, (), controls, (), chosen, ())


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(knowledge(), wide_scenes(), st.sampled_from(["blob.y", "link.w"]))
def test_random_knowledge_on_wide_scenes_simulates_alike(
    source: str, scene: Percepts, controlled: str
) -> None:
    problem = _random_problem(source, controlled)
    ids = [p.ident for p in scene.items]
    intentions = [Intention(s.name, (ids[0], ids[-1])) for s in problem.kb.skills]
    intentions = intentions or [Intention("none", ())]
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(fast_simulation, "WIDE", 2)
        on_columns = _states(problem, scene, intentions)
        planned = _plan(problem)
    assert _states(problem, scene, intentions) == on_columns
    assert _plan(problem) == planned


# ------------------------------------------------------------ column expressions

SPAN = Span(Source("<columns>", ""), 1, 1, 1, 2)
LEAVES = st.sampled_from(
    [Var("a", SPAN), Var("b", SPAN), Var("c", SPAN)]
    + [Num(x, SPAN) for x in (2.0, -0.5, 0.0)]
)
OPERATORS = ["+", "-", "*", "/", "<", ">=", "=", "min", "max", "abs", "sqrt"]
OPERATORS += ["sin", "cos", "atan2", "asin", "floor", "sign", "degrees", "radians"]
ARITY = {"abs": 1, "sqrt": 1, "sin": 1, "cos": 1, "asin": 1, "floor": 1}
ARITY |= {"sign": 1, "degrees": 1, "radians": 1}


def _expressions(depth: int = 3) -> st.SearchStrategy[Expr]:
    return st.recursive(
        LEAVES,
        lambda inner: st.one_of(
            st.builds(
                lambda op, args: Call(op, tuple(args[: ARITY.get(op, 2)]), SPAN),
                st.sampled_from(OPERATORS),
                st.lists(inner, min_size=2, max_size=2),
            ),
            st.builds(lambda t, x, y: If(t, x, y, SPAN), inner, inner, inner),
            st.builds(
                lambda t, x, d: Cond(((t, x),), d, SPAN),
                inner,
                inner,
                st.none() | inner,
            ),
        ),
        max_leaves=8,
    )


def _compiled(text: str, names: dict[str, object], params: list[str]) -> Any:
    scope: dict[str, Any] = {"__builtins__": {}, **names}
    exec(f"def _f({', '.join(params)}):\n    return {text}\n", scope)
    return scope["_f"]


EXPRESSIONS = _expressions()

column_floats = st.lists(
    st.sampled_from([0.0, -0.0, 1.0, -1.0, 0.25, 3.0, 1e308, -1e308, 1e-320, 0.9]),
    min_size=3,
    max_size=6,
)


@settings(max_examples=250, deadline=None)
@given(EXPRESSIONS, column_floats, column_floats, st.sampled_from([0.5, -2.0]))
def test_a_column_expression_gives_each_entity_the_scalar_value(
    expr: Expr, xs: list[float], ys: list[float], c: float
) -> None:
    size = min(len(xs), len(ys))
    xs, ys = xs[:size], ys[:size]
    scalar_names: dict[str, object] = {}
    scalar = SourceWriter({}, {}, {"a": "_a", "b": "_b", "c": "_c"}, scalar_names)
    one = _compiled(scalar.value(expr), {**HELPERS, **scalar_names}, ["_a", "_b", "_c"])
    column_names: dict[str, object] = {}
    writer = ArrayWriter(
        SourceWriter({}, {}, {"a": "_a", "b": "_b", "c": "_c"}, column_names),
        {"a": "_a", "b": "_b", "c": "_c"},
        frozenset({"a", "b"}),
    )
    try:
        text = writer.value(expr, "None")
    except NotColumnar:
        return
    names = {**HELPERS, **column_names, **columnmath.NAMES}
    names.update(columnmath.math_functions())
    many = _compiled(text, names, ["_a", "_b", "_c"])
    expected: list[Any] = []
    for x, y in zip(xs, ys, strict=True):
        try:
            expected.append(one(x, y, c))
        except (ArithmeticError, ValueError, TypeError):
            expected.append("error")
    with np.errstate(over="raise", invalid="raise", divide="raise", under="ignore"):
        try:
            found = many(np.array(xs), np.array(ys), c)
        except (ArithmeticError, ValueError, TypeError, columnmath.Decline):
            found = None  # faults of a rule's arithmetic decline, as in a rule
    if found is None:  # declined: allowed where numpy overflows and Python does not
        return
    # Not declined: no entity's scalar value fails, and each is the same float.
    values = np.broadcast_to(found, size).tolist()
    assert "error" not in expected, (text, expected)
    assert [repr(float(v)) for v in values] == [repr(float(e)) for e in expected], text


def test_a_scalar_error_is_never_hidden_by_a_column() -> None:
    a, b = Var("a", SPAN), Var("b", SPAN)
    cases = [
        Call("/", (a, b), SPAN),
        Call("asin", (a,), SPAN),
        Call("sqrt", (Call("-", (a, Num(2.0, SPAN)), SPAN),), SPAN),
    ]
    names = {**HELPERS, **columnmath.NAMES, **columnmath.math_functions()}
    for expr in cases:
        writer = ArrayWriter(
            SourceWriter({}, {}, {"a": "_a", "b": "_b"}, names),
            {"a": "_a", "b": "_b"},
            frozenset({"a", "b"}),
        )
        many = _compiled(writer.value(expr, "None"), names, ["_a", "_b"])
        raising = np.errstate(over="raise", invalid="raise", divide="raise")
        with raising, pytest.raises((FloatingPointError, columnmath.Decline)):
            many(np.array([0.5, 1.5]), np.array([1.0, 0.0]))


# ------------------------------------------- random rules of the shapes columns take


def _text(expr: Expr, names: dict[str, str]) -> str:
    """An expression as knowledge-file text, its variables renamed by `names`."""
    match expr:
        case Var():
            return names[expr.name]
        case Num():
            return repr(expr.value)
        case Call():
            return f"({expr.op} {' '.join(_text(a, names) for a in expr.args)})"
        case If():
            parts = (expr.test, expr.then, expr.orelse)
            return f"(if {' '.join(_text(p, names) for p in parts)})"
        case Cond():
            clauses = " ".join(
                f"({_text(t, names)} {_text(v, names)})" for t, v in expr.clauses
            )
            default = (
                "" if expr.default is None else f" (t {_text(expr.default, names)})"
            )
            return f"(cond {clauses}{default})"
    raise TypeError(expr)


COLUMN_KNOWLEDGE = """
(concepts
  ((near ^id (?b ?l) ^value ?z)
   :elements ((blob ^id ?b ^x ?x) (link ^id ?l ^w ?w ^v ?v))
   :binds ((?z {bind}))
   :tests ({test})
   :veracity {veracity})
  ((far ^id (?b ?l))
   :elements ((blob ^id ?b) (link ^id ?l ^kind open ^w ?w))
   :veracity (- 1.0 (abs ?w))))
(motives
  ((near ^id (?b ?l))
   :conditions ((blob ^id ?b ^x ?x) (link ^id ?l ^w ?w ^v ?v))
   :function {utility}
   :type maintenance))
(processes
  ((drift ?b ?l)
   :elements ((blob ^id ?b ^x ?x) (link ^id ?l ^w ?w ^v ?v))
   :tests ({test})
   :changes ((link ^id ?l ^w {change} ^v 0.25))))
(skills
  ((push ?b ?l)
   :elements ((blob ^id ?b))
   :control ((blob ^id ?b ^y 1.0))
   :target (near ^id (?b ?l))))
"""


@st.composite
def column_problems(draw: st.DrawFn) -> tuple[Problem, Percepts, str]:
    """Random rules over a wide type of links, and a scene of many links."""
    names = {"a": "?w", "b": "?v", "c": "?x"}
    parts = {
        key: _text(draw(EXPRESSIONS), names)
        for key in ("bind", "veracity", "utility", "change", "test")
    }
    text = COLUMN_KNOWLEDGE.format(**parts)
    kb = compiled(text)
    made = [Percept.make("blob", "B1", {"x": draw(wide_values), "y": 0.0})]
    for index in range(draw(st.integers(2, 6))):
        attrs: dict[str, Any] = {
            "w": draw(wide_values),
            "v": draw(wide_values),
            "kind": draw(st.sampled_from(["open", "shut"])),
        }
        made.append(Percept.make("link", f"L{index + 1}", attrs))
    controls = (ControlSpec("blob", "y", -5.0, 5.0, None),)  # type: ignore[arg-type]
    chosen = Settings(satisfaction_threshold=0.9, step_limit=8)
    return Problem("columns", kb, (), controls, (), chosen, ()), Percepts.of(made), text


@settings(
    max_examples=120 * int(os.environ.get("PUGU_FUZZ_SCALE", "1")),  # as the fuzz tests
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much],
)
@given(column_problems())
def test_random_rules_over_columns_simulate_alike(
    made: tuple[Problem, Percepts, str],
) -> None:
    problem, scene, _ = made
    intentions = [Intention("push", ("B1", "L1"))]
    before = np.geterr()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(fast_simulation, "WIDE", 2)
        on_columns = _states(problem, scene, intentions)
    assert np.geterr() == before  # numpy raises inside the loop's own context only
    assert _states(problem, scene, intentions) == on_columns
    with general_path():
        assert _states(problem, scene, intentions) == on_columns
