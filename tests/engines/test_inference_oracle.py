"""Indexed inference agrees with a naive rematch-until-fixpoint oracle.

The oracle below shares nothing with `pugu.match` or `pugu.inference` except the
rules' compiled evaluators: it tries every assignment of percepts to a
concept's ``:elements`` by `itertools.product` over *all* percepts (no type
or id index), checks types, ids, attribute slots, constants and repeated
variables itself, then every assignment of satisfied beliefs to the positive
``:conditions``, then the negated ones (``1 - v`` at or above the threshold,
an absent belief counting as 0), and evaluates ``:binds``, ``:tests`` and
``:veracity``. A derivation is kept when its clamped veracity exceeds the
inference threshold; per key the highest veracity wins, ties going to the
earlier rule. Whole passes repeat until nothing changes: over every concept
at once for knowledge without negation, and stratum by stratum (the order of
`kb.strata`, nothing else from it) when a condition is negated.

Two knowledge bases are exercised on random states (hypothesis): the rover
domain on random scenes, and a small graph domain written here with a chain
(near -> very-near), two definitions of one predicate (score, max wins), a
recursive transitive concept (reach over links), constants in belief
patterns, and negated conditions in higher strata.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Iterable, Sequence
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pugu.domains import DOMAINS_DIR
from pugu.inference import infer
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.load import Problem, load_problem
from pugu.kb.model import BeliefPattern, Concept, EntityPattern, Slot
from pugu.lang.syntax import Value
from pugu.mind.beliefs import Belief, BeliefKey, Percept
from pugu.mind.state import Percepts
from pugu.settings import Settings

Env = dict[str, Value]

# ---------------------------------------------------------------- the oracle


def _unify(slot: Slot, value: Value | None, env: Env) -> bool:
    """Bind or test `slot` against `value` in place; False when it cannot."""
    if value is None:
        return False
    if slot.var is None:
        return slot.const == value
    if slot.var in env:
        return env[slot.var] == value
    env[slot.var] = value
    return True


def _fits_percept(pattern: EntityPattern, percept: Percept, env: Env) -> bool:
    if pattern.kind != percept.kind or not _unify(pattern.ident, percept.ident, env):
        return False
    return all(_unify(s, dict(percept.attrs).get(s.attr), env) for s in pattern.slots)


def _fits_belief(
    pattern: BeliefPattern, belief: Belief, env: Env, threshold: float
) -> bool:
    if pattern.predicate != belief.predicate or len(pattern.ids) != len(belief.ids):
        return False
    if belief.veracity < threshold:
        return False
    if not all(_unify(s, n, env) for s, n in zip(pattern.ids, belief.ids, strict=True)):
        return False
    return all(_unify(s, dict(belief.attrs).get(s.attr), env) for s in pattern.slots)


def _ground(slots: Sequence[Slot], env: Env) -> tuple[str, ...] | None:
    names: list[str] = []
    for slot in slots:
        value = slot.const if slot.var is None else env.get(slot.var)
        if value is None:
            return None
        names.append(str(value))
    return tuple(names)


def _derive(
    concept: Concept,
    percepts: Sequence[Percept],
    beliefs: dict[BeliefKey, Belief],
    settings: Settings,
) -> Iterable[Belief]:
    """Every belief one rule derives from `percepts` and `beliefs`, naively."""
    rule = concept.rule
    threshold = settings.satisfaction_threshold
    entities = [
        *rule.elements,
        *(c for c in rule.conditions if isinstance(c, EntityPattern)),
    ]
    beliefs_in = [c for c in rule.conditions if isinstance(c, BeliefPattern)]
    positive = [c for c in beliefs_in if not c.negated]
    negative = [c for c in beliefs_in if c.negated]
    known = [beliefs[key] for key in sorted(beliefs)]
    for chosen in itertools.product(percepts, repeat=len(entities)):
        env: Env = {}
        pairs = zip(entities, chosen, strict=True)
        if not all(_fits_percept(p, q, env) for p, q in pairs):
            continue
        for support in itertools.product(known, repeat=len(positive)):
            full = dict(env)
            if not all(
                _fits_belief(p, b, full, threshold)
                for p, b in zip(positive, support, strict=True)
            ):
                continue
            if not all(_absent_enough(p, full, beliefs, threshold) for p in negative):
                continue
            for name, evaluator in rule.binds:
                full[name] = evaluator(full, 0.0)
            if not all(test(full, 0.0) for test in rule.tests):
                continue
            belief = _head(concept, full)
            if belief is not None and belief.veracity > settings.inference_threshold:
                yield belief


def _absent_enough(
    pattern: BeliefPattern,
    env: Env,
    beliefs: dict[BeliefKey, Belief],
    threshold: float,
) -> bool:
    ids = _ground(pattern.ids, env)
    if ids is None:
        return False
    old = beliefs.get((pattern.predicate, ids))
    return 1.0 - (0.0 if old is None else old.veracity) >= threshold


def _head(concept: Concept, env: Env) -> Belief | None:
    ids = _ground(concept.head.ids, env)
    if ids is None:
        return None
    raw = 1.0 if concept.veracity is None else concept.veracity(env, 0.0)
    assert not isinstance(raw, str)
    veracity = min(1.0, max(0.0, float(raw)))
    attrs: dict[str, Value] = {}
    for slot in concept.head.slots:
        value = slot.const if slot.var is None else env.get(slot.var)
        if value is not None:
            attrs[slot.attr] = value
    return Belief.make(concept.name, ids, attrs, veracity)


def oracle(
    kb: KnowledgeBase, percepts: Percepts, settings: Settings
) -> dict[BeliefKey, Belief]:
    """Naive inference: rematch whole groups of concepts until nothing changes."""
    negation = any(
        isinstance(c, BeliefPattern) and c.negated
        for concept in kb.concepts
        for c in concept.rule.conditions
    )
    groups = [s.concepts for s in kb.strata] if negation else [kb.concepts]
    every = list(percepts.items)
    found: dict[BeliefKey, Belief] = {}
    for group in groups:
        ordered = sorted(group, key=lambda c: c.rule.order)
        changed = True
        while changed:
            snapshot = dict(found)
            best: dict[BeliefKey, Belief] = {}
            for concept in ordered:  # earlier rules first: they win ties
                for belief in _derive(concept, every, snapshot, settings):
                    old = best.get(belief.key)
                    if old is None or belief.veracity > old.veracity:
                        best[belief.key] = belief
            changed = False
            for key, belief in best.items():
                old = found.get(key)
                if old is None or belief.veracity > old.veracity:
                    found[key] = belief
                    changed = True
    return found


def assert_same_beliefs(
    kb: KnowledgeBase, percepts: Percepts, settings: Settings
) -> None:
    indexed = {b.key: b for b in infer(kb, percepts, settings).beliefs}
    naive = oracle(kb, percepts, settings)
    assert sorted(indexed) == sorted(naive)
    for key, expected in naive.items():
        got = indexed[key]
        assert got.veracity == pytest.approx(expected.veracity, abs=1e-12), key
        assert [a for a, _ in got.attrs] == [a for a, _ in expected.attrs], key
        for (_, mine), (_, theirs) in zip(got.attrs, expected.attrs, strict=True):
            if isinstance(theirs, float) and isinstance(mine, float):
                assert mine == pytest.approx(theirs, abs=1e-12), key
            else:
                assert mine == theirs, key


# ---------------------------------------------------------------- rover scenes

ROVER_PROBLEM = DOMAINS_DIR / "rover" / "scenarios" / "navigation.pug"
EDGE_ANGLES = [0.0, 45.0, -45.0, 90.0, -90.0, 180.0, -180.0, 46.35]


def finite(low: float, high: float) -> st.SearchStrategy[float]:
    return st.floats(low, high, allow_nan=False, allow_infinity=False)


angles = st.one_of(st.sampled_from(EDGE_ANGLES), finite(-180.0, 180.0))


@st.composite
def rover_scenes(draw: st.DrawFn) -> Percepts:
    made = [
        Percept.make(
            "robot",
            "R1",
            {
                "radius": draw(finite(0.05, 0.5)),
                "move-rate": 0.0,
                "turn-rate": 0.0,
            },
        )
    ]
    for i in range(draw(st.integers(0, 5))):
        made.append(
            Percept.make(
                "object",
                f"O{i + 1}",
                {
                    "type": draw(st.sampled_from(["target", "obstacle"])),
                    "distance": draw(finite(0.1, 12.0)),
                    "angle": draw(angles),
                    "radius": draw(finite(0.05, 1.0)),
                },
            )
        )
    for i in range(draw(st.integers(0, 3))):
        made.append(
            Percept.make(
                "sensor",
                f"S{i + 1}",
                {
                    "distance": draw(finite(0.0, 12.0)),
                    "angle": draw(angles),
                    "radius": 0.05,
                    "held": draw(st.sampled_from([0.0, 1.0])),
                    "grip-rate": 0.0,
                },
            )
        )
    return Percepts.of(made)


@pytest.fixture(scope="module")
def rover() -> Problem:
    return load_problem(ROVER_PROBLEM)


inference_thresholds = st.sampled_from([0.0, 0.0, 0.1, 0.5])
satisfaction_thresholds = st.sampled_from([0.99, 0.99, 0.5, 0.3])


@settings(max_examples=200, deadline=None)
@given(scene=rover_scenes(), inference=inference_thresholds)
def test_rover_inference_matches_oracle(
    rover: Problem, scene: Percepts, inference: float
) -> None:
    chosen = dataclasses.replace(rover.settings, inference_threshold=inference)
    assert_same_beliefs(rover.kb, scene, chosen)


# ---------------------------------------------------------------- graph domain

GRAPH_CONCEPTS = """
(concepts
  ; A node is near when closer than 5 units, graded by its distance.
  ((near ^id ?n ^dist ?d)
   :elements ((node ^id ?n ^dist ?d))
   :tests ((< ?d 5.0))
   :veracity (- 1.0 (/ ?d 5.0)))
  ; A chain: very-near needs near satisfied and reads its ^dist.
  ((very-near ^id ?n)
   :elements ((node ^id ?n))
   :conditions ((near ^id ?n ^dist ?e))
   :veracity (- 1.0 (/ ?e 2.5)))
  ; Two definitions of score with different veracities: the larger wins, a
  ; tie goes to the first (^via 1.0).
  ((score ^id ?n ^via 1.0)
   :elements ((node ^id ?n ^dist ?d))
   :veracity (- 1.1 (/ ?d 2.0)))
  ((score ^id ?n ^via 2.0)
   :elements ((node ^id ?n ^w ?w))
   :veracity ?w)
  ; Transitive closure over links; the strength of a path is the product of
  ; its link weights, and the strongest path wins.
  ((reach ^id (?a ?b) ^strength ?w)
   :elements ((link ^id ?l ^from ?a ^to ?b ^w ?w))
   :veracity ?w)
  ((reach ^id (?a ?c) ^strength ?s)
   :elements ((link ^id ?l ^from ?a ^to ?b ^w ?w))
   :conditions ((reach ^id (?b ?c) ^strength ?t))
   :binds ((?s (* ?w ?t)))
   :veracity ?s)
  ; Constants in belief patterns: an attribute and an id.
  ((second ^id ?n)
   :elements ((node ^id ?n))
   :conditions ((score ^id ?n ^via 2.0)))
  ((hub ^id ?n)
   :elements ((node ^id ?n))
   :conditions ((reach ^id (N0 ?n)))))
"""

NEGATED_CONCEPTS = """
(concepts
  ; A stratum above reach: pairs that no satisfied path joins.
  ((unreached ^id (?a ?b))
   :elements ((node ^id ?a) (node ^id ?b))
   :conditions ((not (reach ^id (?a ?b)))))
  ; A stratum above unreached, with a second, graded negation.
  ((isolated ^id ?a ^dist ?d)
   :elements ((node ^id ?a ^dist ?d))
   :conditions ((unreached ^id (?a ?a)) (near ^id ?a) (not (score ^id ?a)))))
"""

GRAPH_SCENARIO = """
(scenario graph
  :percepts ((node ^id N0 ^dist 1.0 ^w 0.5)
             (link ^id L0 ^from N0 ^to N0 ^w 0.5))
  :goals ({goals}))
"""


def write_graph_problem(path: Path, negation: bool) -> Path:
    goals = "(hub ^id N0) (second ^id N0) (very-near ^id N0)"
    if negation:
        goals += " (isolated ^id N0)"
    text = GRAPH_CONCEPTS + (NEGATED_CONCEPTS if negation else "")
    path.write_text(text + GRAPH_SCENARIO.format(goals=goals), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def graph(tmp_path_factory: pytest.TempPathFactory) -> Problem:
    folder = tmp_path_factory.mktemp("graph")
    return load_problem(write_graph_problem(folder / "graph.pug", negation=False))


@pytest.fixture(scope="module")
def graph_negated(tmp_path_factory: pytest.TempPathFactory) -> Problem:
    folder = tmp_path_factory.mktemp("graph-negated")
    return load_problem(write_graph_problem(folder / "negated.pug", negation=True))


weights = st.one_of(st.sampled_from([0.0, 0.5, 0.75, 0.9, 1.0]), finite(0.0, 1.0))
dists = st.one_of(st.sampled_from([0.0, 0.8, 2.5, 5.0]), finite(0.0, 10.0))


@st.composite
def link_graphs(draw: st.DrawFn) -> Percepts:
    count = draw(st.integers(0, 6))
    nodes = [f"N{i}" for i in range(count)]
    made: list[Percept] = []
    for name in nodes:
        attrs: dict[str, Value] = {"dist": draw(dists)}
        weight = draw(st.none() | weights)  # no ^w: score's second rule fails
        if weight is not None:
            attrs["w"] = weight
        made.append(Percept.make("node", name, attrs))
    if nodes:
        pairs = st.tuples(st.sampled_from(nodes), st.sampled_from(nodes), weights)
        for i, (a, b, w) in enumerate(draw(st.lists(pairs, max_size=10))):
            made.append(Percept.make("link", f"L{i}", {"from": a, "to": b, "w": w}))
    return Percepts.of(made)


@settings(max_examples=200, deadline=None)
@given(
    scene=link_graphs(),
    satisfaction=satisfaction_thresholds,
    inference=inference_thresholds,
)
def test_graph_inference_matches_oracle(
    graph: Problem, scene: Percepts, satisfaction: float, inference: float
) -> None:
    chosen = dataclasses.replace(
        graph.settings,
        satisfaction_threshold=satisfaction,
        inference_threshold=inference,
    )
    assert_same_beliefs(graph.kb, scene, chosen)


@settings(max_examples=200, deadline=None)
@given(
    scene=link_graphs(),
    satisfaction=satisfaction_thresholds,
    inference=inference_thresholds,
)
def test_stratified_negation_matches_oracle(
    graph_negated: Problem, scene: Percepts, satisfaction: float, inference: float
) -> None:
    chosen = dataclasses.replace(
        graph_negated.settings,
        satisfaction_threshold=satisfaction,
        inference_threshold=inference,
    )
    assert_same_beliefs(graph_negated.kb, scene, chosen)


# ---------------------------------------------------------------- the oracle itself


def test_oracle_on_a_known_graph(graph_negated: Problem) -> None:
    """The oracle's answer on a hand-checked graph, so it is not vacuous."""
    scene = Percepts.of(
        [
            Percept.make("node", "N0", {"dist": 1.0, "w": 0.25}),
            Percept.make("node", "N1", {"dist": 4.0}),
            Percept.make("node", "N2", {"dist": 0.0, "w": 1.0}),
            Percept.make("node", "N3", {"dist": 2.0}),
            Percept.make("link", "L0", {"from": "N0", "to": "N1", "w": 0.9}),
            Percept.make("link", "L1", {"from": "N1", "to": "N2", "w": 0.8}),
            Percept.make("link", "L2", {"from": "N1", "to": "N2", "w": 0.6}),
        ]
    )
    chosen = dataclasses.replace(graph_negated.settings, satisfaction_threshold=0.5)
    found = oracle(graph_negated.kb, scene, chosen)
    assert found[("reach", ("N1", "N2"))].veracity == 0.8  # max of two links
    assert math.isclose(found[("reach", ("N0", "N2"))].veracity, 0.9 * 0.8)
    assert ("reach", ("N2", "N0")) not in found
    assert found[("score", ("N2",))].attr("via") == 1.0  # 1.0 vs 1.0: first rule
    assert found[("score", ("N0",))].attr("via") == 1.0  # 0.6 beats 0.25
    assert ("second", ("N2",)) not in found
    assert ("hub", ("N2",)) in found  # via the two-link path
    assert ("very-near", ("N0",)) in found  # near 0.8 >= 0.5, 1 - 1/2.5
    assert ("very-near", ("N1",)) not in found  # near 0.2 < 0.5
    assert ("unreached", ("N2", "N0")) in found
    assert ("unreached", ("N0", "N2")) not in found
    # N1: near 0.2 fails the threshold; N2: score 1.0, so (not score) fails.
    assert ("isolated", ("N1",)) not in found
    assert ("isolated", ("N2",)) not in found
    # N3: unreached from itself, near 0.6, score 0.1 (no ^w for the second rule).
    assert found[("isolated", ("N3",))].attr("dist") == 2.0
    assert_same_beliefs(graph_negated.kb, scene, chosen)
