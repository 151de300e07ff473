"""The fast tier agrees with the reference, at its two doors.

Mostly: whole rules as generated code against the interpreted matcher, on
random rules.

Random knowledge (concepts, motives, processes and skills over two entity
types, with constants and repeated variables in patterns, numeric and symbol
values, positive and negated conditions with bound and unbound ids, binds,
tests and expressions that can fail) is compiled; on random percepts the
fast tier's closure (`pugu.fast.inference.closure`) must give exactly what
the reference closure (`pugu.inference.closure`, by `pugu.match.match_rule`)
gives: the same beliefs (values compared by their text, so ``-0.0`` differs
from ``0.0``); one cycle of its loop (`pugu.fast.simulation.Runner`) the
same utilities, controls, changes and next state as the reference cycle
(`pugu.cycle.reference_cycle`), or a decline; and when the reference
raises, the doors raise the same error. Incremental inference (`since`)
must equal a fresh one.

Last, planning with simulations that share steps with earlier runs
(`pugu.simulation.shared_with`) must give the same plans, statistics and trace
events as planning that simulates every run from its start.
"""

from __future__ import annotations

import dataclasses
import importlib
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from helpers import compiled, knowledge, reference_or_error, scenes
from helpers import random_problem as problem
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from pugu import cycle
from pugu.domains import DOMAINS_DIR, resolve
from pugu.errors import PugError
from pugu.fast import inference as fast
from pugu.fast.compiled import compiled as generated
from pugu.fast.decline import Decline
from pugu.kb.knowledge_base import KnowledgeBase, compile_knowledge
from pugu.kb.load import Problem, load_problem
from pugu.lang.build import build_document
from pugu.lang.reader import read_text
from pugu.lang.syntax import Value
from pugu.mind.beliefs import Percept
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import Percepts, State
from pugu.processing import Processing, initial_percepts
from pugu.settings import Settings
from pugu.simulation import trajectory
from pugu.task import plan_task
from pugu.trace.tracer import ListTracer

# `pugu.inference` and `pugu.utility` the modules (the package exports functions
# of the same names).
inference = importlib.import_module("pugu.inference")
utility = importlib.import_module("pugu.utility")
motion = importlib.import_module("pugu.motion")


def text(state: State) -> list[str]:
    """Beliefs with exact values: repr tells -0.0 from 0.0."""
    return [repr(b.to_json()) for b in state.beliefs]


NEVER = Target(("never", ()), False)
"""A target no knowledge here reaches."""


def one_cycle(
    made: Problem, state: State, intentions: list[Intention], fast_tier: bool
) -> Any:
    """One cycle from `state` by the fast tier's loop or the reference, as text.

    The fast tier's answer is None where it declines; the reference's is
    the error it raises, if it raises one.
    """
    processing = Processing.of(made, intentions)
    goals = frozenset(b.key for b in state.beliefs)
    done: set[Any] = set()
    if not fast_tier:
        found = reference_or_error(
            cycle.reference_cycle, processing, state, 0, NEVER, goals, done, True
        )
        return repr(found) + repr(sorted(done))
    runner = cycle.runner(processing)
    if runner is None:
        return None
    try:
        step = next(iter(runner.run(state, 0, NEVER, goals, done, True)))
    except Decline:
        return None
    return repr(step) + repr(sorted(done))


def check_one_cycle_of_each_tier(
    made: Problem, state: State, intentions: list[Intention]
) -> None:
    """The fast tier's cycle equals the reference one (it may decline only
    where the reference raises); and the door (`pugu.cycle.cycles`) gives the
    reference's step or error."""
    expected = one_cycle(made, state, intentions, fast_tier=False)
    found = one_cycle(made, state, intentions, fast_tier=True)
    # The fast tier may decline only where the reference raises: the random
    # knowledge's one control is declared, its entities exist and its values
    # are floats and symbols, so nothing else asks for the reference.
    if expected.startswith("(Step("):
        assert found == expected
    else:
        assert found is None or found == expected
    processing = Processing.of(made, intentions)
    goals = frozenset(b.key for b in state.beliefs)
    door = reference_or_error(_first, cycle.cycles, processing, state, NEVER, goals)
    reference = reference_or_error(
        _first, _reference_cycles, processing, state, NEVER, goals
    )
    assert repr(door) == repr(reference)


thresholds = st.sampled_from([0.99, 0.5, 0.0, 1.0])
floors = st.sampled_from([0.0, 0.0, 0.3])


def random_cases(examples: int) -> Any:
    """Hypothesis settings for `examples` random cases (more in the slow run)."""
    return settings(
        max_examples=examples,
        deadline=None,
        suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
    )


def check_generated_inference_equals_matching(
    source: str, scene: Percepts, satisfied: float, floor: float
) -> None:
    kb = compiled(source)
    chosen = Settings(satisfaction_threshold=satisfied, inference_threshold=floor)
    expected = reference_or_error(inference.closure, kb, scene, chosen)
    if isinstance(expected, PugError):
        with pytest.raises(PugError) as raised:
            inference.infer(kb, scene, chosen)
        assert str(raised.value) == str(expected)
        return
    assert text(fast.closure(kb, scene, chosen)) == text(expected)


def check_incremental_inference_equals_a_fresh_one(
    source: str, before: Percepts, after: Percepts, satisfied: float
) -> None:
    kb = compiled(source)
    chosen = Settings(satisfaction_threshold=satisfied)
    try:
        previous = fast.closure(kb, before, chosen)
        fresh = fast.closure(kb, after, chosen)
    except Decline:
        assume(False)
    again = fast.closure(kb, after, chosen, since=previous)
    assert text(again) == text(fresh)


def _mixed(before: Percepts, after: Percepts) -> Percepts:
    """`before`, with the percepts `after` has (same type and id) replaced."""
    swapped = {(p.kind, p.ident): p for p in after.items}
    return Percepts.of([swapped.get((p.kind, p.ident), p) for p in before.items])


def check_reuse_with_some_percepts_unchanged(
    source: str, before: Percepts, after: Percepts, satisfied: float
) -> None:
    kb = compiled(source)
    chosen = Settings(satisfaction_threshold=satisfied)
    later = _mixed(before, after)
    try:
        previous = fast.closure(kb, before, chosen)
        fresh = fast.closure(kb, later, chosen)
    except Decline:
        assume(False)
    assert text(fast.closure(kb, later, chosen, previous)) == text(fresh)


def inferred(
    source: str, scene: Percepts, satisfied: float, closure: Callable[..., State]
) -> tuple[KnowledgeBase, Settings, State]:
    """The random knowledge, its settings and the closure of `scene`; a case
    whose closure fails is skipped."""
    kb = compiled(source)
    chosen = Settings(satisfaction_threshold=satisfied)
    try:
        state = closure(kb, scene, chosen)
    except PugError:
        assume(False)
    return kb, chosen, state


def check_generated_motives_processes_and_skills_equal_matching(
    source: str, scene: Percepts, satisfied: float, data: st.DataObject
) -> None:
    kb, chosen, state = inferred(source, scene, satisfied, inference.closure)
    names = ["B1", "B2", "B1", "B2", "B3", "L1", "X"]
    args = data.draw(st.lists(st.tuples(*[st.sampled_from(names)] * 2), max_size=3))
    intentions = [Intention(s.name, a) for s in kb.skills for a in args]
    check_one_cycle_of_each_tier(problem(kb, chosen), state, intentions)


def check_default_paths_report_what_the_reference_reports(
    source: str, scene: Percepts, satisfied: float
) -> None:
    kb, chosen, state = inferred(source, scene, satisfied, inference.infer)
    made = problem(kb, chosen)
    processing = Processing.of(made)
    target = NEVER
    goals = frozenset(b.key for b in state.beliefs)
    outcomes = [
        repr(reference_or_error(_first, run, processing, state, target, goals))
        for run in (cycle.cycles, _reference_cycles)
    ]
    assert outcomes[0] == outcomes[1]


def _first(run: Any, processing: Processing, state: State, *rest: Any) -> Any:
    """The first step `run` gives from `state` at step 0, recorded."""
    target, goals = rest
    return next(run(processing, state, 0, target, goals, set(), True))


def _reference_cycles(*args: Any) -> Any:
    """`pugu.cycle.reference_cycle`'s step, as the first of `cycles`."""
    yield cycle.reference_cycle(*args)[0]


def test_the_generator_makes_rules_that_load() -> None:
    """The strategies are not vacuous: a fixed draw loads and infers."""
    document = build_document(
        read_text(
            "(concepts ((c0 ^id (?a ?a) ^v ?x) :elements ((blob ^id ?a ^x ?x))"
            " :veracity (/ 1.0 ?x)))"
        )
    )
    kb = compile_knowledge([document.module], {})
    scene = Percepts.of([Percept.make("blob", "B1", {"x": 2.0})])
    state = fast.closure(kb, scene, Settings())
    assert [b.to_json()["veracity"] for b in state.beliefs] == [0.5]
    assert generated(kb).concepts[0] is not None


PROPERTIES: dict[str, tuple[Callable[..., None], tuple[Any, ...]]] = {
    "generated_inference_equals_matching": (
        check_generated_inference_equals_matching,
        (
            knowledge(),
            scenes(),
            thresholds,
            floors,
        ),
    ),
    "incremental_inference_equals_a_fresh_one": (
        check_incremental_inference_equals_a_fresh_one,
        (
            knowledge(),
            scenes(),
            scenes(),
            thresholds,
        ),
    ),
    "reuse_with_some_percepts_unchanged": (
        check_reuse_with_some_percepts_unchanged,
        (
            knowledge(),
            scenes(),
            scenes(),
            thresholds,
        ),
    ),
    "generated_motives_processes_and_skills_equal_matching": (
        check_generated_motives_processes_and_skills_equal_matching,
        (
            knowledge(),
            scenes(),
            thresholds,
            st.data(),
        ),
    ),
    "default_paths_report_what_the_reference_reports": (
        check_default_paths_report_what_the_reference_reports,
        (
            knowledge(),
            scenes(),
            thresholds,
        ),
    ),
}


def random_test(name: str, examples: int) -> Any:
    """The property `name` as a test over `examples` random cases."""
    check, strategies = PROPERTIES[name]
    wrap: Any = given(*strategies)
    return random_cases(examples)(wrap(check))


test_generated_inference_equals_matching = random_test(
    "generated_inference_equals_matching", 40
)
test_incremental_inference_equals_a_fresh_one = random_test(
    "incremental_inference_equals_a_fresh_one", 40
)
test_reuse_with_some_percepts_unchanged = random_test(
    "reuse_with_some_percepts_unchanged", 40
)
test_generated_motives_processes_and_skills_equal_matching = random_test(
    "generated_motives_processes_and_skills_equal_matching", 40
)
test_default_paths_report_what_the_reference_reports = random_test(
    "default_paths_report_what_the_reference_reports", 40
)


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PROPERTIES))
def test_many_more_random_rules(name: str) -> None:
    random_test(name, 1000)()


# ------------------------------------------------- veracities at the threshold

BOUNDARIES = """
(concepts
  ((base ^id (?a ?b) ^v ?x) :elements ((blob ^id ?a ^x ?x) (blob ^id ?b)) :veracity ?x)
  ((bound ^id (?a ?b))
   :elements ((blob ^id ?a) (blob ^id ?b)) :conditions ((base ^id (?a ?b))))
  ((scan ^id (?a ?b) ^v ?y)
   :elements ((blob ^id ?a)) :conditions ((base ^id (?a ?b) ^v ?y)))
  ((negated ^id (?a ?b))
   :elements ((blob ^id ?a) (blob ^id ?b)) :conditions ((not (base ^id (?a ?b))))))
(motives
  ((bound ^id (?a ?b)) :conditions ((bound ^id (?a ?b))) :function 1.0
   :type maintenance))
(skills
  ((push ?a ?b) :elements ((blob ^id ?a)) :conditions ((base ^id (?a ?b)))
   :control ((blob ^id ?a ^y $MISMATCH)) :target (negated ^id (?a ?b))))
"""


@pytest.mark.parametrize("threshold", [0.0, 0.25, 0.5, 0.75, 1.0])
@pytest.mark.parametrize("floor", [0.0, 0.25, 0.5])
def test_veracities_exactly_at_the_thresholds(threshold: float, floor: float) -> None:
    document = build_document(read_text(BOUNDARIES))
    kb = compile_knowledge([document.module], {})
    xs = [0.0, 0.25, 0.5, 0.75, 1.0]
    scene = Percepts.of(
        [Percept.make("blob", f"B{i}", {"x": x, "y": 0.0}) for i, x in enumerate(xs)]
    )
    chosen = Settings(satisfaction_threshold=threshold, inference_threshold=floor)
    expected = inference.closure(kb, scene, chosen)
    assert text(fast.closure(kb, scene, chosen)) == text(expected)
    assert {b.predicate for b in expected.beliefs} >= {"base", "negated"}
    intentions = [
        Intention("push", (f"B{i}", f"B{j}")) for i in range(5) for j in (0, 4)
    ]
    made = problem(kb, chosen)
    cycled = one_cycle(made, expected, intentions, fast_tier=True)
    assert cycled is not None  # the loop takes it
    assert cycled == one_cycle(made, expected, intentions, fast_tier=False)


SURELY_FLOAT = """
(functions
  ((*gap ?a ?b) :value (- ?a (+ ?b 0.5)))
  ((*half ?a) :binds ((?h (*gap ?a 0.0))) :value (*gap ?h -0.25)))
(concepts
  ((difference ^id (?b) ^v ?v)
   :elements ((blob ^id ?b ^x ?x ^y ?y))
   :binds ((?v (- ?x (* ?y 1.0))))
   :veracity (- ?v 1.5))
  ((floats ^id (?b) ^v ?v)
   :elements ((blob ^id ?b ^x ?x ^y ?y))
   :binds ((?v (+ (max (abs 2.5) (min 1.0 3.0)) ?x)))
   :veracity (+ (- ?x) (abs (- ?y 0.5)) (*half ?x)))
  ((negated-difference ^id (?b) ^v ?v)
   :elements ((blob ^id ?b ^x ?x))
   :binds ((?v (- 1.0 ?x ?x)))
   :veracity (* (*gap ?x ?x) ?v)))
"""


@pytest.mark.parametrize(
    "x, y",
    [(3, True), (True, 2), (2**53 + 1, 1), (4.0, -0.0), ("red", 1.0), (1.0, "blue")],
    ids=["int", "bool", "big int", "negative zero", "symbol x", "symbol y"],
)
def test_values_known_to_be_floats_are_checked_as_the_reference_checks_them(
    x: Value, y: Value
) -> None:
    """Differences with a float operand, abs/min/max of floats and functions
    whose value is a float are checked only for being finite: with ints,
    bools and symbols (which the Python API lets through) the generated path
    still gives what matching gives, or the same error."""
    document = build_document(read_text(SURELY_FLOAT))
    kb = compile_knowledge([document.module], {})
    codes = generated(kb).concepts
    lines = [line for code in codes if code for line in code[1].lines]
    assert sum("- _w" in line and "!= 0.0" in line for line in lines) == 6
    assert not any("_type(" in line for line in lines)  # only finite checks
    scene = Percepts.of([Percept.make("blob", "B1", {"x": x, "y": y})])
    expected = reference_or_error(inference.closure, kb, scene, Settings())
    if isinstance(expected, PugError):
        assert isinstance(x, str) or isinstance(y, str)
        with pytest.raises(PugError) as raised:
            inference.infer(kb, scene, Settings())
        assert str(raised.value) == str(expected)
        return
    assert expected.beliefs  # not vacuous
    assert text(fast.closure(kb, scene, Settings())) == text(expected)


def test_the_rovers_rules_with_user_functions_equal_matching_along_a_plan() -> None:
    """Processes whose changes call the rover's functions (inlined in generated
    code), and its skills and motives, give what matching gives at every step."""
    loaded = load_problem(resolve("rover/obstacles"))
    intentions = [
        Intention("move-to", ("R1", "O3")),
        Intention("avoid-on-left", ("R1", "O1")),
        Intention("avoid-on-right", ("R1", "O2")),
    ]
    target = Target(("robot-at", ("R1", "O3")), False)
    steps = list(trajectory(loaded, initial_percepts(loaded), intentions, target))
    assert len(steps) > 50
    for step in steps[:-1]:
        cycled = one_cycle(loaded, step.state, intentions, fast_tier=True)
        assert cycled is not None  # the loop takes every state of the plan
        assert cycled == one_cycle(loaded, step.state, intentions, fast_tier=False)


# ------------------------------------------- runs that share steps with others

CORRIDOR = """
(scenario corridor
  :knowledge ("{rover}")
  :percepts ((robot ^id R1 ^radius 0.15)
             {obstacles}
             (object ^id O9 ^type target ^distance 7.2 ^angle -2.0 ^radius 0.4))
  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0))
             (sensor ^grip-rate (-1.0 1.0)))
  :goals ((robot-at ^id (R1 O9))))
"""


def _corridor(folder: Path) -> Path:
    """Four obstacles across the way (x ahead, y left, radius), the last far off."""
    made = []
    for number, (x, y, radius) in enumerate(
        [(1.9, 0.39, 0.36), (3.14, -0.04, 0.33), (4.07, 0.33, 0.3), (5.0, -0.41, 0.31)],
        1,
    ):
        distance, angle = math.hypot(x, y), math.degrees(math.atan2(y, x))
        made.append(
            f"(object ^id O{number} ^type obstacle ^distance {distance!r} "
            f"^angle {angle!r} ^radius {radius})"
        )
    rover = (DOMAINS_DIR / "rover" / "rover.pug").resolve()
    path = folder / "corridor.pug"
    text = CORRIDOR.format(rover=rover, obstacles=" ".join(made))
    path.write_text(text, encoding="utf-8")
    return path


def _planned(problem: Problem, shared: bool, monkeypatch: pytest.MonkeyPatch) -> Any:
    counts: list[int] = []
    real = motion.Simulations._shared

    def spy(self: Any, key: Any) -> Any:
        found = real(self, key) if shared else None
        counts.append(len(found.steps) if found else 0)
        return found

    monkeypatch.setattr(motion.Simulations, "_shared", spy)
    tracer = ListTracer()
    result = plan_task(problem, tracer)
    monkeypatch.undo()
    plans = [
        [
            (m.intentions, m.steps, m.utility, m.final, m.negative)
            for m in p.motion_plans
        ]
        for p in result.plans
    ]
    stats = dataclasses.replace(result.stats, seconds=0.0)
    return (result.status, plans, stats, tracer.events), sum(counts)


def test_runs_that_share_steps_give_the_same_plans_and_traces(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    for path in (resolve("rover/obstacles"), _corridor(tmp_path)):
        problem = load_problem(path)
        with_sharing, shared_steps = _planned(problem, True, monkeypatch)
        without, none = _planned(problem, False, monkeypatch)
        assert shared_steps > 0 and none == 0
        assert with_sharing == without
