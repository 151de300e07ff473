"""Inference, simulation, planning and JSON output on hostile problems.

Mutated rover problems, and rover scenes whose percepts have missing
attributes, huge or tiny numbers, and symbols such as ``nan`` and ``inf``
where numbers belong. Either the run ends (and its JSON has no NaN) or it
raises a `PugError`.
"""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fuzz import harness
from fuzz.strategies import PROBLEM_SEEDS, examples, mutations
from pugu.errors import PugError

VALUES = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False).map(repr),
    st.sampled_from(("0.0", "1e308", "-1e308", "5e-324", "0.4", "3.0", "-45.0")),
    st.sampled_from(("nan", "inf", "-inf", "target", "obstacle", "R1")),
)
ATTRIBUTES = ("type", "distance", "angle", "radius", "held")


@st.composite
def percept(draw: st.DrawFn, kind: str, ident: str) -> str:
    names = draw(st.lists(st.sampled_from(ATTRIBUTES), unique=True, max_size=5))
    pairs = " ".join(f"^{name} {draw(VALUES)}" for name in names)
    return f"({kind} ^id {ident} {pairs})"


@st.composite
def scene(draw: st.DrawFn) -> str:
    count = draw(st.integers(0, 3))
    robot = draw(percept("robot", "R1"))
    objects = [draw(percept("object", f"O{i + 1}")) for i in range(count)]
    goal = draw(st.sampled_from(("robot-at", "robot-oblique", "robot-facing")))
    return f"""(scenario fuzzed
  :percepts ({robot} {" ".join(objects)})
  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))
  :goals (({goal} ^id (R1 O1))))"""


@examples(200)
@given(
    seed=st.sampled_from(PROBLEM_SEEDS),
    edits=mutations(harness.GENTLE_OPS, 2),
)
def test_mutated_problems_run_or_raise_pug_errors(
    seed: harness.Seed, edits: list[harness.Mutation]
) -> None:
    try:
        harness.engine_target(harness.mutate(seed.text, edits), seed.with_knowledge)
    except PugError as error:
        error.render()


@examples(200)
@given(text=scene())
def test_hostile_percepts_run_or_raise_pug_errors(text: str) -> None:
    try:
        harness.engine_target(text, with_knowledge=True)
    except PugError as error:
        error.render()


def test_the_campaign_finding_of_an_overflowing_utility() -> None:
    seed = next(s for s in PROBLEM_SEEDS if s.name == "obstacles+rover")
    old = "(cond ((< ?d (+ ?rr ?or)) -20.0) (t 0.0))"
    assert old in seed.text
    text = seed.text.replace(old, "(cond ((< ?d (+ ?rr ?or)) -20.0) (t -1e308))")
    try:
        harness.engine_target(text)
    except PugError as error:
        error.render()
