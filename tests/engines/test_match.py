"""The reference matcher (`pugu.match.match_rule`), on rules written here.

One rule matches ``:elements`` against percepts (by type, id and attribute
patterns), then ``:conditions`` against beliefs (satisfied: veracity at or
above the threshold; ``(not X)``: 1 - v, an absent belief 0), then
``:binds`` in order, then ``:tests``; each way it matches is one environment
(paper 3.1, 4.4; docs/architecture.md). Environments name variables without
their ``?``.
"""

from __future__ import annotations

from collections.abc import Mapping

from pugu.kb.check import check_documents
from pugu.kb.diagnostics import Severity
from pugu.kb.knowledge_base import KnowledgeBase, compile_knowledge
from pugu.kb.model import Rule
from pugu.lang.build import build_document
from pugu.lang.reader import read_text
from pugu.lang.syntax import Value
from pugu.match import Scene, match_rule
from pugu.mind.beliefs import Belief, Percept
from pugu.mind.state import Beliefs, Percepts

# Concepts the rules below name in their conditions.
BASE = """
  ((lit ^id ?o) :elements ((object ^id ?o)))
  ((hidden ^id ?o) :elements ((object ^id ?o)))
  ((sees ^id (?r ?o)) :elements ((robot ^id ?r) (object ^id ?o)))
"""


def knowledge(concepts: str, more: str = "") -> KnowledgeBase:
    """Concepts (the first one under test, then `BASE`) checked and compiled."""
    document = build_document(read_text(f"(concepts {concepts} {BASE}) {more}"))
    errors = [d for d in check_documents([document]) if d.severity is Severity.ERROR]
    assert not errors, errors
    return compile_knowledge([document.module], {})


def rule(concept: str) -> Rule:
    return knowledge(concept).concepts[0].rule


def percept(type_: str, ident: str, **attrs: Value) -> Percept:
    return Percept.make(type_, ident, attrs)


def belief(predicate: str, ids: str, veracity: float, **attrs: Value) -> Belief:
    return Belief.make(predicate, tuple(ids.split()), attrs, veracity)


def scene(
    percepts: list[Percept], beliefs: tuple[Belief, ...] = (), threshold: float = 0.99
) -> Scene:
    return Scene(
        Percepts.of(percepts), Beliefs.of({b.key: b for b in beliefs}), threshold
    )


def matches(
    rule: Rule, scene: Scene, env: Mapping[str, Value] | None = None
) -> list[dict[str, Value]]:
    return list(match_rule(rule, scene, env))


ROBOTS_AND_OBJECTS = [
    percept("object", "O2", x=3.0, kind="rock"),
    percept("robot", "R2", x=1.0),
    percept("object", "O1", x=1.0, kind="sand"),
    percept("robot", "R1", x=0.0),
]


def test_an_element_matches_each_percept_of_its_type_in_id_order() -> None:
    found = matches(
        rule("((here ^id ?o) :elements ((object ^id ?o ^x ?x)))"),
        scene(ROBOTS_AND_OBJECTS),
    )
    assert found == [{"o": "O1", "x": 1.0}, {"o": "O2", "x": 3.0}]


def test_matches_come_in_element_order_each_element_in_id_order() -> None:
    found = matches(
        rule("((pair ^id (?r ?o)) :elements ((robot ^id ?r) (object ^id ?o ^x ?x)))"),
        scene(ROBOTS_AND_OBJECTS),
    )
    assert [(e["r"], e["o"]) for e in found] == [
        ("R1", "O1"),
        ("R1", "O2"),
        ("R2", "O1"),
        ("R2", "O2"),
    ]


def test_no_percept_of_the_type_means_no_match() -> None:
    found = matches(
        rule("((here ^id ?d) :elements ((dock ^id ?d)))"), scene(ROBOTS_AND_OBJECTS)
    )
    assert found == []


def test_a_constant_filters_and_a_missing_attribute_means_no_match() -> None:
    percepts = [
        percept("object", "O1", x=1.0, kind="rock"),
        percept("object", "O2", x=2.0, kind="sand"),
        percept("object", "O3", kind="rock"),  # no ^x
        percept("object", "O4", x=4.0),  # no ^kind
    ]
    rock = rule("((rock ^id ?o) :elements ((object ^id ?o ^kind rock ^x ?x)))")
    assert matches(rock, scene(percepts)) == [{"o": "O1", "x": 1.0}]
    at_two = rule("((two ^id ?o) :elements ((object ^id ?o ^x 2.0)))")
    assert matches(at_two, scene(percepts)) == [{"o": "O2"}]


def test_a_repeated_variable_holds_one_value() -> None:
    links = [
        percept("link", "L1", start="A", end="A"),
        percept("link", "L2", start="A", end="B"),
        percept("link", "L3", start="B", end="B"),
    ]
    loop = rule("((loop ^id ?l) :elements ((link ^id ?l ^start ?a ^end ?a)))")
    assert [e["l"] for e in matches(loop, scene(links))] == ["L1", "L3"]
    level = rule(
        "((level ^id (?r ?o)) :elements ((robot ^id ?r ^x ?x) (object ^id ?o ^x ?x)))"
    )
    found = matches(level, scene(ROBOTS_AND_OBJECTS))
    assert [(e["r"], e["o"]) for e in found] == [("R2", "O1")]


def test_an_id_constant_or_a_bound_id_looks_up_one_percept() -> None:
    percepts = [
        *ROBOTS_AND_OBJECTS,
        percept("link", "L1", to="O2"),
        percept("link", "L2", to="O9"),  # names no object
        percept("link", "L3", to=2.0),  # not an id
        percept("link", "L4", to="R1"),  # an id, but of a robot
    ]
    named = rule("((named ^id ?r) :elements ((robot ^id ?r) (object ^id O2 ^x ?x)))")
    assert matches(named, scene(percepts)) == [
        {"r": "R1", "x": 3.0},
        {"r": "R2", "x": 3.0},
    ]
    linked = rule(
        "((linked ^id (?l ?o)) :elements ((link ^id ?l ^to ?o) (object ^id ?o)))"
    )
    assert matches(linked, scene(percepts)) == [{"l": "L1", "o": "O2"}]


def test_a_belief_condition_holds_at_or_above_the_threshold() -> None:
    shown = rule(
        "((shown ^id ?o) :elements ((object ^id ?o)) :conditions ((lit ^id ?o)))"
    )
    beliefs = (belief("lit", "O1", 1.0), belief("lit", "O2", 0.995))
    objects = [percept("object", name) for name in ("O1", "O2", "O3")]

    def shown_at(threshold: float) -> list[Value]:
        return [e["o"] for e in matches(shown, scene(objects, beliefs, threshold))]

    assert shown_at(0.99) == ["O1", "O2"]  # O3 has no belief: veracity 0
    assert shown_at(0.995) == ["O1", "O2"]  # exactly at the threshold holds
    assert shown_at(0.996) == ["O1"]
    assert shown_at(0.0) == ["O1", "O2"]  # an absent belief is never matched


def test_a_condition_binds_ids_and_attributes_from_the_beliefs_that_hold() -> None:
    seen = rule(
        "((seen ^id (?r ?o) ^range ?g)"
        " :elements ((robot ^id ?r))"
        " :conditions ((sees ^id (?r ?o) ^range ?g)))"
    )
    beliefs = (
        belief("sees", "R1 O2", 1.0, range=3.0),
        belief("sees", "R1 O1", 1.0, range=1.0),
        belief("sees", "R2 O1", 0.5, range=2.0),  # not satisfied
        belief("sees", "R2 O2", 1.0),  # no ^range
    )
    found = matches(seen, scene(ROBOTS_AND_OBJECTS, beliefs))
    assert found == [
        {"r": "R1", "o": "O1", "g": 1.0},
        {"r": "R1", "o": "O2", "g": 3.0},
    ]


def test_a_negated_condition_holds_when_one_minus_the_veracity_does() -> None:
    visible = rule(
        "((visible ^id ?o)"
        " :elements ((object ^id ?o)) :conditions ((not (hidden ^id ?o))))"
    )
    objects = [percept("object", name) for name in ("O1", "O2", "O3", "O4")]
    beliefs = (
        belief("hidden", "O1", 1.0),
        belief("hidden", "O2", 0.005),  # 1 - v = 0.995
        belief("hidden", "O3", 0.4),  # 1 - v = 0.6
    )

    def visible_at(threshold: float) -> list[Value]:
        return [e["o"] for e in matches(visible, scene(objects, beliefs, threshold))]

    assert visible_at(0.99) == ["O2", "O4"]  # O4: no belief, veracity 0
    assert visible_at(0.5) == ["O2", "O3", "O4"]
    assert visible_at(1.0) == ["O4"]


def test_a_negated_condition_binds_nothing() -> None:
    visible = rule(
        "((visible ^id ?o)"
        " :elements ((object ^id ?o)) :conditions ((not (hidden ^id ?o))))"
    )
    found = matches(visible, scene([percept("object", "O1")]))
    assert found == [{"o": "O1"}]


def test_binds_run_in_order_and_tests_filter_the_matches() -> None:
    ahead = rule(
        "((ahead ^id (?r ?o) ^gap ?d)"
        " :elements ((robot ^id ?r ^x ?x) (object ^id ?o ^x ?ox))"
        " :binds ((?d (- ?ox ?x)) (?twice (* 2.0 ?d)))"
        " :tests ((> ?twice 3.0)))"
    )
    found = matches(ahead, scene(ROBOTS_AND_OBJECTS))
    assert found == [
        {"r": "R1", "x": 0.0, "o": "O2", "ox": 3.0, "d": 3.0, "twice": 6.0},
        {"r": "R2", "x": 1.0, "o": "O2", "ox": 3.0, "d": 2.0, "twice": 4.0},
    ]


def test_tests_see_the_belief_conditions_bindings() -> None:
    far = rule(
        "((far ^id (?r ?o))"
        " :elements ((robot ^id ?r))"
        " :conditions ((sees ^id (?r ?o) ^range ?g))"
        " :tests ((> ?g 2.0)))"
    )
    beliefs = (
        belief("sees", "R1 O1", 1.0, range=1.0),
        belief("sees", "R1 O2", 1.0, range=3.0),
    )
    found = matches(far, scene(ROBOTS_AND_OBJECTS, beliefs))
    assert [(e["r"], e["o"]) for e in found] == [("R1", "O2")]


def test_pre_bound_parameters_narrow_the_matches_and_are_kept() -> None:
    pair = rule("((pair ^id (?r ?o)) :elements ((robot ^id ?r) (object ^id ?o)))")
    world = scene(ROBOTS_AND_OBJECTS)
    given = {"r": "R2"}
    assert matches(pair, world, given) == [
        {"r": "R2", "o": "O1"},
        {"r": "R2", "o": "O2"},
    ]
    assert given == {"r": "R2"}  # the caller's mapping is not changed
    assert matches(pair, world, {"r": "R2", "o": "O2"}) == [{"r": "R2", "o": "O2"}]
    assert matches(pair, world, {"o": "O9"}) == []
    # A bound variable that no pattern names is carried through.
    assert matches(pair, world, {"r": "R1", "extra": 1.0})[0]["extra"] == 1.0


def test_a_motive_matches_entity_patterns_among_its_conditions() -> None:
    kb = knowledge(
        "((shown ^id ?o) :elements ((object ^id ?o)))",
        "(motives ((shown ^id ?o)"
        " :conditions ((object ^id ?o ^kind rock) (lit ^id ?o))"
        " :function 1.0 :type maintenance))",
    )
    (motive,) = kb.motives
    beliefs = (belief("lit", "O1", 1.0), belief("lit", "O2", 1.0))
    found = matches(motive.rule, scene(ROBOTS_AND_OBJECTS, beliefs))
    assert found == [{"o": "O2"}]  # O1 is sand
