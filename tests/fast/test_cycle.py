"""The fast tier's simulation loop against the reference cycle, at the door.

`pugu.fast.simulation.Runner` runs whole cycles in the knowledge base's
generated loop (`pugu.fast.loop`); `pugu.cycle.reference_cycle` calls the
reference engines. Every trajectory, plan, trace and error must be the same
whichever runs: here the reference is forced by making `Runner.of` decline.
"""

from __future__ import annotations

import dataclasses
import pickle
from collections.abc import Callable
from fractions import Fraction
from functools import partial
from pathlib import Path
from typing import Any

import pytest
from fuzz.harness import general_path, planned
from helpers import compiled, knowledge, reference_or_error, scenes
from helpers import faulty_scenario as faulty
from helpers import random_problem as problem
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pugu import cycle
from pugu.cli import main
from pugu.domains import resolve
from pugu.errors import PugEvaluationError
from pugu.fast import simulation as fast_simulation
from pugu.fast.decline import Decline
from pugu.fast.simulation import Runner
from pugu.inference import infer
from pugu.kb.knowledge_base import compile_knowledge
from pugu.kb.load import load_problem
from pugu.lang.build import build_document
from pugu.lang.reader import read_text
from pugu.lang.syntax import ControlSpec
from pugu.mind.beliefs import Percept
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import Percepts
from pugu.processing import Processing, compute_controls, initial_percepts
from pugu.settings import Settings
from pugu.simulation import trajectory
from pugu.task import plan_task

SCENARIOS = [
    "rover/navigation",
    "rover/obstacles",
    "rover/delivery",
    "rover/selection",
    "vacuum/doorway",
    "vacuum/recharge",
]


def steps_text(
    problem: Any, start: Percepts, intentions: list[Intention], target: Target
) -> str:
    """A trajectory's steps, or the error it ends with, as text."""
    found = reference_or_error(
        lambda: list(trajectory(problem, start, intentions, target))
    )
    return repr(found)


def both(run: Callable[[], Any]) -> tuple[Any, Any]:
    """`run()` in the generated loop, then on the general path."""
    fast = run()
    with general_path():
        slow = run()
    return fast, slow


@pytest.mark.parametrize("name", SCENARIOS)
def test_plans_and_traces_are_the_same_on_both_paths(name: str) -> None:
    loaded = load_problem(resolve(name))
    fast, slow = both(lambda: planned(loaded))
    views, errors, cpu_limit = fast
    assert dict(views)["the plan"].startswith("(<PlanStatus.SOLVED: 'solved'>")
    assert errors == [] and not cpu_limit
    assert fast == slow  # reprs, which tell -0.0 from 0.0


def test_a_pid_scenario_plans_alike_whether_its_other_skills_run_fast_or_not() -> None:
    """The tier declines the PID skill; its proportional sibling runs fast."""
    loaded = load_problem(resolve("mooring/hold-pid"))
    fast, slow = both(lambda: planned(loaded))
    assert dict(fast[0])["the plan"].startswith("(<PlanStatus.SOLVED: 'solved'>")
    assert fast == slow


@pytest.mark.parametrize("name", SCENARIOS)
def test_no_cycle_of_a_shipped_scenario_falls_back(
    name: str, monkeypatch: pytest.MonkeyPatch, general_cycles: list[int]
) -> None:
    """The generated loop runs every cycle the planner simulates."""
    monkeypatch.setattr(cycle, "predict", None)  # would fail if reached
    assert plan_task(load_problem(resolve(name))).status.value == "solved"
    assert general_cycles == []


def test_the_rover_takes_the_generated_loop() -> None:
    """The shipped rover knowledge is all generated and all simple."""
    loaded = load_problem(resolve("rover/obstacles"))
    intentions = (Intention("move-to", ("R1", "O3")),)
    processing = Processing.of(loaded, intentions)
    assert cycle.runner(processing) is not None
    assert all(stratum.simple for stratum in loaded.kb.strata)


def test_a_cycle_the_loop_cannot_finish_is_replayed(
    monkeypatch: pytest.MonkeyPatch, loop_starts: list[int]
) -> None:
    """A loop that fails at some cycles is replayed there and starts again after."""
    loaded = load_problem(resolve("rover/obstacles"))
    start = infer(loaded.kb, initial_percepts(loaded), loaded.settings)
    intentions = [
        Intention("move-to", ("R1", "O3")),
        Intention("avoid-on-left", ("R1", "O1")),
    ]
    target = Target(("robot-at", ("R1", "O3")), False)
    real_of = Runner.of
    calls: list[int] = []

    def flaky_of(*given_to_of: Any) -> Runner:
        loop = real_of(*given_to_of)
        (intention, code), *rest = loop.skills

        def flaky(*given: Any) -> Any:
            calls.append(len(calls))
            if len(calls) % 3 == 2:
                raise Decline("replay this cycle")
            return code(*given)

        skills: Any = ((intention, flaky), *rest)
        return dataclasses.replace(loop, skills=skills)

    def steps() -> list[Any]:
        return list(trajectory(loaded, start.percepts, intentions, target))

    expected = steps()
    del loop_starts[:]
    monkeypatch.setattr(Runner, "of", staticmethod(flaky_of))
    assert steps() == expected
    assert len(expected) > 30
    assert len(loop_starts) > 10 and loop_starts[0] == 0  # again after each replay


def _broken_skill_run(monkeypatch: pytest.MonkeyPatch, skill: Any) -> None:
    """Simulate (move-to R1 O3) with the loop's skill rule replaced by `skill`."""
    loaded = load_problem(resolve("rover/obstacles"))
    start = infer(loaded.kb, initial_percepts(loaded), loaded.settings)
    intentions = [Intention("move-to", ("R1", "O3"))]
    target = Target(("robot-at", ("R1", "O3")), False)
    real_of = Runner.of

    def broken_of(*given_to_of: Any) -> Runner:
        skills: Any = ((intentions[0], skill),)
        return dataclasses.replace(real_of(*given_to_of), skills=skills)

    monkeypatch.setattr(Runner, "of", staticmethod(broken_of))
    list(trajectory(loaded, start.percepts, intentions, target))


@pytest.mark.parametrize("error", [RuntimeError, NameError, AssertionError])
def test_a_bug_in_the_fast_tier_propagates(
    error: type[Exception], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Only `Decline` (and faults raised in generated code) reach the reference."""

    def broken(*_: Any) -> Any:
        raise error("a bug")

    with pytest.raises(error, match="a bug"):
        _broken_skill_run(monkeypatch, broken)


def test_a_fault_raised_by_pugus_own_python_is_a_bug(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A ZeroDivisionError from pugu's own Python (here, code compiled as if
    in pugu/fast/simulation.py), called from the generated loop, is no decline."""
    scope: dict[str, Any] = {}
    code = "def divide(*_):\n    return 1.0 / 0.0\n"
    exec(compile(code, fast_simulation.__file__, "exec"), scope)
    with pytest.raises(ZeroDivisionError):
        _broken_skill_run(monkeypatch, scope["divide"])


def test_a_fault_of_a_python_number_type_is_reported_where_it_arises() -> None:
    """A Fraction from the Python API divides by zero in fractions.py, inside
    a generated rule: the fast tier declines and the reference locates it."""
    text = (
        "(concepts ((far ^id ?t) :elements ((thing ^id ?t ^x ?x))"
        " :veracity (/ 1.0 (- ?x ?x))))"
    )
    kb = compile_knowledge([build_document(read_text(text)).module], {})
    odd: Any = Fraction(1)  # not a Value, but the Python API lets it through
    scene = Percepts.of([Percept.make("thing", "T1", {"x": odd})])
    with pytest.raises(PugEvaluationError, match="division by zero") as raised:
        infer(kb, scene, Settings())
    assert "concept far" in str(raised.value)


def _nested(count: int) -> str:
    """Element patterns enough to nest more blocks than CPython compiles."""
    return " ".join(f"(thing ^id ?v{i})" for i in range(count))


TOO_LARGE = """
(concepts
  ((far ^id ?t) :elements ((thing ^id ?t ^x ?x)) :veracity (min 1.0 ?x))
  {concept})
(skills
  ((push ?t) :elements ((thing ^id ?t))
   :control ((thing ^id ?t ^speed (* 0.5 $MISMATCH))) :target (far ^id ?t)))
(processes
  ((move ?t) :elements ((thing ^id ?t ^speed ?v)) :changes ((thing ^id ?t ^x ?v)))
  {process})
"""


@pytest.mark.parametrize("part", ["concept", "process"])
def test_knowledge_too_large_for_generated_code_runs_by_the_reference(
    part: str, general_cycles: list[int]
) -> None:
    """A rule whose generated code would nest too deeply for CPython declines
    the fast tier, for every command alike: the reference runs it."""
    big = f"((big ^id ?v0) :elements ({_nested(24)}))"
    moving = f"((spin ?v0) :elements ({_nested(24)}) :changes ((thing ^id ?v0 ^y 0.0)))"
    text = TOO_LARGE.format(
        concept=big if part == "concept" else "",
        process=moving if part == "process" else "",
    )
    kb = compile_knowledge([build_document(read_text(text)).module], {})
    made = problem(kb, Settings(step_limit=30))
    controls = (ControlSpec("thing", "speed", -1.0, 1.0, None),)  # type: ignore[arg-type]
    made = dataclasses.replace(made, controls=controls)
    scene = Percepts.of(
        [Percept.make("thing", "T1", {"x": 0.0, "y": 0.0, "speed": 0.0})]
    )
    intentions = [Intention("push", ("T1",))]
    target = Target(("far", ("T1",)), False)
    fast = steps_text(made, scene, intentions, target)
    assert "far" in fast and "Error" not in fast
    assert general_cycles  # the reference ran them
    with general_path():
        assert steps_text(made, scene, intentions, target) == fast


def test_knowledge_that_is_not_all_simple_runs_in_the_loop(
    general_cycles: list[int],
) -> None:
    """Concepts that read beliefs: the loop infers by `pugu.inference`, no fallback."""
    document = build_document(read_text(LAYERED))
    kb = compile_knowledge([document.module], {})
    assert not all(stratum.simple for stratum in kb.strata)
    made = problem(kb, Settings(step_limit=8))
    scene = Percepts.of(
        [
            Percept.make("blob", "B1", {"x": 0.0, "y": 1.0}),
            Percept.make("blob", "B2", {"x": 5.0, "y": 1.0}),
        ]
    )
    intentions = [Intention("push", ("B1", "B2"))]
    target = Target(("near", ("B1", "B2")), False)

    def steps() -> str:
        return repr(list(trajectory(made, scene, intentions, target)))

    fast = steps()
    assert general_cycles == []
    with general_path():
        slow = steps()
    assert fast == slow
    assert "near" in fast


LAYERED = """
(concepts
  ((far ^id (?a ?b)) :elements ((blob ^id ?a ^x ?x) (blob ^id ?b ^x ?z))
   :veracity (/ (abs (- ?z ?x)) 10.0))
  ((near ^id (?a ?b)) :conditions ((not (far ^id (?a ?b))))
   :elements ((blob ^id ?a) (blob ^id ?b))))
(skills
  ((push ?a ?b) :elements ((blob ^id ?a) (blob ^id ?b))
   :control ((blob ^id ?a ^y 1.0)) :target (near ^id (?a ?b))))
(processes
  ((drift ?a) :elements ((blob ^id ?a ^y ?y)) :changes ((blob ^id ?a ^x ?y))))
"""


CONTROLS = """
(concepts
  ((far ^id (?a ?b)) :elements ((blob ^id ?a ^x ?x) (blob ^id ?b))
   :veracity (/ ?x 10.0)))
(skills
  ((push ?a ?b) :elements ((blob ^id ?a) (blob ^id ?b))
   :control ((blob ^id {who} ^{what} 1.0)) :target (far ^id (?a ?b))))
(processes
  ((drift ?a) :elements ((blob ^id ?a ^y ?y)) :changes ((blob ^id ?a ^x ?y))))
"""


@pytest.mark.parametrize(
    ("who", "what"), [("?a", "z"), ("B9", "y")], ids=["undeclared", "unknown"]
)
def test_a_control_outside_the_caps_is_handled_as_the_general_path_does(
    who: str, what: str
) -> None:
    """An undeclared attribute is written uncapped; an unknown entity is an error."""
    document = build_document(read_text(CONTROLS.format(who=who, what=what)))
    kb = compile_knowledge([document.module], {})
    chosen = Settings(step_limit=6)
    made = problem(kb, chosen)
    scene = Percepts.of(
        [
            Percept.make("blob", "B1", {"x": 0.0, "y": 1.0}),
            Percept.make("blob", "B2", {"x": 0.0, "y": 1.0}),
        ]
    )
    intentions = [Intention("push", ("B1", "B2"))]
    target = Target(("far", ("B1", "B2")), False)

    fast, slow = both(partial(steps_text, made, scene, intentions, target))
    assert fast == slow
    assert ("'z'" in fast) if what == "z" else ("not in the state" in fast)


def test_a_trajectory_that_keeps_needing_the_general_path_stays_on_it(
    loop_starts: list[int],
) -> None:
    """An undeclared control fails every cycle's loop: it stops being started."""
    text = CONTROLS.format(who="?a", what="z").replace("^x ?y", "^x 0.5")
    kb = compile_knowledge([build_document(read_text(text)).module], {})
    made = problem(kb, Settings(step_limit=10))
    scene = Percepts.of(
        [
            Percept.make("blob", "B1", {"x": 0.0, "y": 1.0}),
            Percept.make("blob", "B2", {"x": 0.0, "y": 1.0}),
        ]
    )
    intentions = [Intention("push", ("B1", "B2"))]
    steps = list(
        trajectory(made, scene, intentions, Target(("far", ("B1", "B2")), False))
    )
    assert len(steps) == 10
    assert loop_starts == list(range(cycle.GIVE_UP))


@pytest.mark.parametrize("value", [2, True], ids=["int", "bool"])
def test_ints_and_bools_from_the_python_api_simulate_as_on_the_general_path(
    value: int, general_cycles: list[int]
) -> None:
    """The loop leaves a state holding an int or a bool to the general path."""
    loaded = load_problem(resolve("rover/obstacles"))
    start = Percepts.of(
        p.replaced({"distance": value}) if p.ident == "O2" else p
        for p in initial_percepts(loaded).items
    )
    intentions = [Intention("move-to", ("R1", "O3"))]
    target = Target(("robot-at", ("R1", "O3")), False)

    steps = partial(steps_text, loaded, start, intentions, target)
    fast = steps()
    assert general_cycles[:1] == [0]  # the loop left the first cycle to it
    assert len(general_cycles) < 10  # and took the floats that followed
    with general_path():
        assert steps() == fast


def test_percept_sets_pickle_without_their_hash() -> None:
    loaded = load_problem(resolve("rover/obstacles"))
    percepts = initial_percepts(loaded)
    hash(percepts)
    copy = pickle.loads(pickle.dumps(percepts))
    assert copy._hash is None  # a hash is valid in one process only
    assert copy == percepts and hash(copy) == hash(percepts)


@pytest.mark.parametrize(
    "part",
    [
        {"function": "(/ 1.0 (- ?d 4.0))"},  # a motive, at step 4
        {"change": "1e308", "distance": "1e308"},  # an attribute overflows
        {"change": "(- 0.0 (/ 1.0 (- ?d 4.0)))"},  # a process, at step 1
    ],
)
def test_a_fault_is_reported_alike(
    part: dict[str, str],
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """A fault inside the generated loop is reported as the general path reports it."""
    path = faulty(tmp_path, **part)

    def errors() -> tuple[int, str]:
        code = main(["simulate", str(path), "--intention", "(go R1 O1)"])
        return code, capsys.readouterr().err

    fast, slow = both(errors)
    assert fast[0] == 2 and "at step" in fast[1]
    assert fast == slow


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(knowledge(), scenes(), st.sampled_from([0.99, 0.5, 0.0]))
def test_random_knowledge_simulates_alike(
    source: str, scene: Percepts, satisfied: float
) -> None:
    tick = "((tick) :elements ((blob ^id ?b ^x ?x)) :changes ((blob ^id ?b ^x 0.5)))"
    if "(processes " in source:  # every blob with ^x moves: a trajectory
        source = source.replace("(processes ", f"(processes {tick} ", 1)
    else:
        source += f"\n(processes {tick})"
    kb = compiled(source)
    chosen = Settings(satisfaction_threshold=satisfied, step_limit=12)
    random = problem(kb, chosen)
    skills = list(kb.skills)
    ids = [p.ident for p in scene.items]
    intentions = [Intention(s.name, (ids[0], ids[-1])) for s in skills] or [
        Intention("none", ())
    ]  # an intention without a skill does nothing
    target = Target(("c0", ("none", "none")), False)  # never reached

    def steps() -> Any:
        return reference_or_error(
            lambda: list(trajectory(random, scene, intentions, target))
        )

    fast, slow = both(steps)
    assert repr(fast) == repr(slow)


def test_a_percept_set_cannot_be_given_other_rows() -> None:
    percepts = initial_percepts(load_problem(resolve("rover/navigation")))
    with pytest.raises(AttributeError):
        percepts.rows = {}  # type: ignore[misc]
    with pytest.raises(AttributeError):
        percepts.tables = {}  # type: ignore[misc]


def test_an_intention_with_the_wrong_number_of_arguments_fails_as_the_reference() -> (
    None
):
    """Skills are bound to their arguments only when the number fits (review)."""
    loaded = load_problem(resolve("rover/navigation"))
    state = infer(loaded.kb, initial_percepts(loaded), loaded.settings)
    wrong = [Intention("move-to", ("R1",))]
    processing = Processing.of(loaded, wrong)
    assert cycle.runner(processing) is None  # the fast tier declines it
    with pytest.raises(Exception) as reference:
        compute_controls(loaded, state, wrong)
    target = Target(("robot-at", ("R1", "O1")), False)
    with pytest.raises(Exception) as default:
        list(trajectory(loaded, state.percepts, wrong, target))
    assert "_bind" not in str(reference.value)  # matching's error, not generated code's
    assert type(default.value) is type(reference.value)
    assert str(default.value) == str(reference.value)
