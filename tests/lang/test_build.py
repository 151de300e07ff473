from __future__ import annotations

import pytest

from pugu.domains import DOMAINS_DIR
from pugu.errors import PugDefinitionError
from pugu.lang.build import build_document
from pugu.lang.reader import read_file, read_text
from pugu.lang.syntax import Call, Cond, MotiveKind, Num, Special, Sym, Var

ROVER = DOMAINS_DIR / "rover" / "rover.pug"


def build(text: str):  # type: ignore[no-untyped-def]
    return build_document(read_text(text, "t.pug"))


def test_rover_knowledge_has_the_papers_counts() -> None:
    module = build_document(read_file(ROVER)).module
    assert len(module.concepts) == 6
    assert len(module.skills) == 6
    assert len(module.motives) == 3
    assert len(module.processes) == 5
    assert [f.name for f in module.functions] == ["*dd", "*da", "wrap-angle"]


def test_concept_fields_become_records() -> None:
    doc = build(
        "(concepts ((robot-at ^id (?r ?o) ^distance ?d)"
        " :elements ((robot ^id ?r ^radius ?rr) (object ^id ?o ^distance ?d))"
        " :binds ((?b (- ?d ?rr)))"
        " :veracity (cond ((> ?b 10.0) 0.0) (t 1.0))))"
    )
    (concept,) = doc.module.concepts
    assert concept.head.name == "robot-at"
    assert concept.head.ids == (Var("r", None), Var("o", None))  # type: ignore[arg-type]
    assert concept.head.relation
    assert [e.name for e in concept.elements] == ["robot", "object"]
    assert concept.binds[0][0] == "b"
    assert isinstance(concept.veracity, Cond)
    assert concept.veracity.default == Num(1.0, None)  # type: ignore[arg-type]


def test_skill_target_may_be_negated_and_control_uses_mismatch() -> None:
    doc = build(
        "(skills ((avoid ?r ?o) :elements ((robot ^id ?r))"
        " :control ((robot ^id ?r ^turn-rate (* $gain $MISMATCH)))"
        " :target (not (approaching ^id (?r ?o)))))"
    )
    (skill,) = doc.module.skills
    assert skill.target.negated and skill.target.name == "approaching"
    (update,) = skill.control
    attr, expr = update.values[0]
    assert attr == "turn-rate"
    assert isinstance(expr, Call)
    assert expr.args == (Special("gain", None), Special("MISMATCH", None))  # type: ignore[arg-type]


def test_motive_type_becomes_an_enum() -> None:
    doc = build(
        "(motives ((g ^id ?x) :conditions ((thing ^id ?x)) :function 1.0"
        " :type maintenance))"
    )
    assert doc.module.motives[0].kind is MotiveKind.MAINTENANCE


def test_scenario_fields() -> None:
    doc = build(
        '(scenario s :knowledge ("k.pug") :percepts ((robot ^id R1 ^kind rover'
        " ^radius 0.15)) :controls ((robot ^move-rate (-0.5 0.5)))"
        " :goals ((robot-at ^id (R1 O1))) :settings ((step-limit 100)))"
    )
    scenario = doc.scenario
    assert scenario is not None
    assert [k for k, _ in scenario.knowledge] == ["k.pug"]
    percept = scenario.percepts[0]
    assert percept.attrs == (("kind", "rover"), ("radius", 0.15))
    assert (scenario.controls[0].low, scenario.controls[0].high) == (-0.5, 0.5)
    assert scenario.settings[0].value == 100.0


def test_equality_ignores_spans() -> None:
    one = build("(concepts ((c ^id ?x) :elements ((t ^id ?x)) :veracity 1.0))")
    two = build(
        "(concepts\n  ((c ^id ?x)\n   :elements ((t ^id ?x))\n   :veracity 1.0))"
    )
    assert one.module.concepts == two.module.concepts


def test_symbols_in_expressions_are_constants() -> None:
    doc = build(
        "(concepts ((c ^id ?x) :elements ((t ^id ?x ^k ?k)) :tests ((= ?k target))))"
    )
    test = doc.module.concepts[0].tests[0]
    assert isinstance(test, Call) and test.args[1] == Sym("target", None)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("(concepts ((c ^id ?x) :bogus 1))", "unknown field :bogus"),
        (
            "(concepts ((c ^id ?x) :veracity 1 :veracity 2))",
            "duplicate field :veracity",
        ),
        ("(skills ((s ?x) :elements ()))", "skill s has no :target"),
        ("(motives ((m ^id ?x) :function 1 :type sometimes))", "bad :type"),
        ("(widgets)", "unknown section"),
        ("(concepts ((c ^id ?x) :veracity (cond (1 2) (t 3) (4 5))))", "after the (t"),
        ("(concepts ((c ^id ?x) :veracity (if 1 2)))", "if takes 3 arguments"),
        ("(concepts ((c ^id ?x) :elements ((t ^a))))", "^a has no value"),
        ("(skills ((s ?x ?x) :target (c ^id ?x)))", "duplicate parameter"),
        ("(scenario s :controls ((robot ^m (1.0 -1.0))))", "is empty"),
        ("(scenario s :percepts ((robot ^radius 1)))", "has no ^id"),
    ],
)
def test_bad_forms_name_the_rule_and_what_was_expected(text: str, message: str) -> None:
    with pytest.raises(PugDefinitionError) as caught:
        build(text)
    assert message in caught.value.message
    assert "expected" in caught.value.message
    assert caught.value.span is not None
