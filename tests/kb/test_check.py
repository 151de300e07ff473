"""The checker: each diagnostic from a small source, and its guarantees."""

from __future__ import annotations

from pathlib import Path

import pytest

from pugu.domains import shipped_files
from pugu.errors import (
    PugDefinitionError,
    PugError,
    PugResourceError,
    PugScenarioError,
    PugSyntaxError,
)
from pugu.kb.check import check_documents, error_code
from pugu.kb.check_graph import path_between
from pugu.kb.check_index import name_span
from pugu.kb.diagnostics import Severity
from pugu.kb.knowledge_base import compile_knowledge, declared_parameters
from pugu.kb.load import files_documents, load_problem, read_documents
from pugu.lang.build import Document, build_document
from pugu.lang.reader import read_text
from pugu.lang.span import Source, Span

BASE = """
(concepts
  ((robot-at ^id (?r ?o) ^distance ?d)
   :elements ((robot ^id ?r) (object ^id ?o ^distance ?d))
   :veracity (- 1.0 (/ ?d 10.0))))
"""
"""One concept every case may build on."""

SKILL = """
(skills
  ((move-to ?r ?o)
   :elements ((robot ^id ?r) (object ^id ?o ^angle ?a))
   :control ((robot ^id ?r ^move-rate (* 0.5 $MISMATCH)))
   :target (robot-at ^id (?r ?o))))
"""

SCENARIO = """
(scenario s
  :percepts ((robot ^id R1 ^radius 0.15)
             (object ^id O1 ^distance 3.0 ^angle 60.0))
  :controls ((robot ^move-rate (-0.5 0.5)))
  :goals ((robot-at ^id (R1 O1))){extra})
"""
PROBLEM = SCENARIO.format(extra="")


def concept(fields: str, head: str = "(c ^id (?r ?o))") -> str:
    """A concept over a robot ?r and an object ?o with the given fields."""
    return f"""
(concepts
  ({head}
   :elements ((robot ^id ?r) (object ^id ?o ^distance ?d ^angle ?a))
   {fields}))
"""


def documents(*texts: str) -> list[Document]:
    return [
        build_document(read_text(text, f"f{number}.pug"))
        for number, text in enumerate(texts, 1)
    ]


def codes(*texts: str) -> list[str]:
    return [d.code for d in check_documents(documents(*texts))]


KNOWLEDGE_CASES = [
    ("clean", BASE + SKILL, []),
    ("unbound-in-veracity", concept(":veracity ?q"), ["E101"]),
    (
        "bind-before-its-variable",
        concept(":binds ((?x (+ ?y 1.0)) (?y 2.0)) :veracity ?x"),
        ["E101"],
    ),
    ("bind-after-its-variable", concept(":binds ((?y 2.0) (?x ?y)) :veracity ?x"), []),
    ("unbound-in-head", concept("", "(c ^id (?r ?o) ^speed ?s)"), ["E101"]),
    ("unbound-head-id", concept("", "(c ^id (?r ?z))"), ["E101"]),
    ("bind-gives-head-attribute", concept(":binds ((?s 1.0))", "(c ^id ?r ^s ?s)"), []),
    ("unbound-in-tests", concept(":tests ((> ?q 1.0))"), ["E101"]),
    (
        "negated-before-binder",
        BASE
        + concept(":conditions ((not (robot-at ^id (?r ?x))) (robot-at ^id (?r ?x)))"),
        ["E101"],
    ),
    (
        "negated-after-binder",
        BASE
        + concept(":conditions ((robot-at ^id (?r ?x)) (not (robot-at ^id (?x ?r))))"),
        [],
    ),
    (
        "unbound-control-id",
        BASE + SKILL.replace("(robot ^id ?r ^move-rate", "(robot ^id ?x ^move-rate"),
        ["E101"],
    ),
    (
        "unbound-in-target",
        BASE + SKILL.replace("(robot-at ^id (?r ?o))", "(robot-at ^id (?r ?z))"),
        ["E101"],
    ),
    (
        "parameter-never-bound",
        BASE + SKILL.replace("(move-to ?r ?o)", "(move-to ?r ?o ?p)"),
        ["W201"],
    ),
    (
        "motive-function-unbound",
        BASE
        + """(motives ((robot-at ^id (?r ?o)) :conditions ((robot-at ^id (?r ?o)))
                        :function ?d :type achievement))""",
        ["E101"],
    ),
    (
        "motive-head-unbound",
        BASE
        + """(motives ((robot-at ^id (?r ?o)) :conditions ((robot ^id ?r))
                        :function 1.0 :type achievement))""",
        ["E101"],
    ),
    ("function-unbound", "(functions ((f ?x) :value (+ ?x ?y)))", ["E101", "W206"]),
    (
        "function-bind-order",
        "(functions ((f ?x) :binds ((?a (* ?b 2.0)) (?b ?x)) :value ?a))",
        ["E101", "W206"],
    ),
    ("unknown-function", concept(":veracity (squirt ?d)"), ["E102"]),
    ("builtin-arity", concept(":veracity (atan2 ?d)"), ["E103"]),
    (
        "function-arity",
        "(functions ((f ?x) :value ?x))" + concept(":veracity (f ?d ?a)"),
        ["E103"],
    ),
    ("direct-recursion", "(functions ((f ?x) :value (f ?x)))", ["E104", "W206"]),
    (
        "mutual-recursion",
        "(functions ((f ?x) :value (g ?x)) ((g ?x) :value (h ?x))"
        " ((h ?x) :value (f ?x)))",
        ["E104"],
    ),
    ("builtin-name", "(functions ((sqrt ?x) :value ?x))", ["E105", "W206"]),
    ("special-form-name", "(functions ((cond ?x) :value ?x))", ["E105", "W206"]),
    ("t-name", "(functions ((t ?x) :value ?x))", ["E105", "W206"]),
    ("duplicate-skill", BASE + SKILL + SKILL, ["E106"]),
    (
        "duplicate-function",
        "(functions ((f ?x) :value ?x) ((f ?y) :value ?y))"
        + concept(":veracity (f ?d)"),
        ["E106"],
    ),
    (
        "duplicate-parameter",
        "(parameters (k 1.0) (k 2.0))" + concept(":veracity $k"),
        ["E106"],
    ),
    (
        "duplicate-process",
        """(processes
             ((p ?r) :elements ((robot ^id ?r ^v ?v))
                     :changes ((robot ^id ?r ^x ?v)))
             ((p ?r) :elements ((robot ^id ?r ^v ?v))
                     :changes ((robot ^id ?r ^y ?v))))""",
        ["E106"],
    ),
    ("two-rules-for-one-concept", BASE + BASE, []),
    (
        "unknown-condition",
        BASE + concept(":conditions ((robot-att ^id (?r ?o)))"),
        ["E107"],
    ),
    (
        "unknown-target",
        BASE + SKILL.replace(":target (robot-at", ":target (robot-near"),
        ["E107"],
    ),
    (
        "percept-type-target",
        BASE + SKILL.replace(":target (robot-at", ":target (robot"),
        ["E107"],
    ),
    (
        "unknown-motive-head",
        BASE
        + """(motives ((robot-near ^id (?r ?o)) :conditions ((robot-at ^id (?r ?o)))
                        :function 1.0 :type achievement))""",
        ["E107"],
    ),
    ("percept-condition", concept(":conditions ((robot ^id ?r ^radius ?rr))"), []),
    (
        "concept-in-elements",
        BASE + BASE.replace("(robot ^id ?r)", "(robot-at ^id ?r)"),
        ["E108"],
    ),
    ("mismatch-in-veracity", concept(":veracity $MISMATCH"), ["E109"]),
    (
        "mismatch-in-function",
        "(functions ((f ?x) :value (* ?x $MISMATCH)))" + concept(":veracity (f ?d)"),
        ["E109"],
    ),
    (
        "mismatch-in-changes",
        "(processes ((p ?r) :elements ((robot ^id ?r))"
        " :changes ((robot ^id ?r ^x $MISMATCH))))",
        ["E109"],
    ),
    ("distribution-in-veracity", concept(":veracity (gaussian 0.5 0.1)"), ["E123"]),
    ("distribution-in-tests", concept(":tests ((< (uniform 0 1) 0.5))"), ["E123"]),
    (
        "distribution-in-function",
        "(functions ((f ?x) :value (gaussian ?x 1.0)))" + concept(":veracity (f ?d)"),
        ["E123"],
    ),
    (
        "distribution-inside-a-control",
        BASE + SKILL.replace("(* 0.5 $MISMATCH)", "(* 0.5 (gaussian $MISMATCH 0.1))"),
        ["E123"],
    ),
    (
        "distribution-in-a-distribution",
        BASE + SKILL.replace("(* 0.5 $MISMATCH)", "(gaussian (uniform 0 1) 0.1)"),
        ["E123"],
    ),
    (
        "distribution-as-a-control",
        BASE + SKILL.replace("(* 0.5 $MISMATCH)", "(gaussian (* 0.5 $MISMATCH) 0.05)"),
        [],
    ),
    (
        "distribution-as-a-change",
        "(processes ((p ?r) :elements ((robot ^id ?r ^x ?x))"
        " :changes ((robot ^id ?r ^x (uniform (- ?x) ?x)))))",
        [],
    ),
    ("unknown-parameter", concept(":veracity $gain"), ["E110"]),
    ("symbol-in-arithmetic", concept(":veracity (+ target 1.0)"), ["E111"]),
    ("symbol-in-comparison", concept(":tests ((= ?a target) (/= ?a t))"), []),
    ("symbol-in-logic", concept(":tests ((and t (> ?d 1.0)))"), []),
    (
        "negation-cycle",
        concept(":conditions ((not (d ^id (?r ?o))))")
        + concept(":conditions ((c ^id (?r ?o)))", "(d ^id (?r ?o))"),
        ["E112"],
    ),
    ("negated-self", concept(":conditions ((not (c ^id (?r ?o))))"), ["E112"]),
    ("positive-recursion", concept(":conditions ((c ^id (?o ?r)))"), []),
    ("id-count", BASE + concept(":conditions ((robot-at ^id ?r))"), ["E116"]),
    (
        "expression-depth",
        concept(":veracity " + "(+ 1.0 " * 101 + "1.0" + ")" * 101),
        ["E117"],
    ),
    ("unused-function", "(functions ((f ?x) :value ?x))", ["W206"]),
    ("unused-parameter", "(parameters (k 1.0))", ["W207"]),
    ("negated-percept", concept(":conditions ((not (robot ^id ?r)))"), ["W208"]),
    (
        "missing-head-attribute",
        BASE + concept(":conditions ((robot-at ^id (?r ?o) ^angle ?x))"),
        ["W210"],
    ),
    (
        "negated-attribute",
        BASE + concept(":conditions ((not (robot-at ^id (?r ?o) ^distance 1.0)))"),
        ["W211"],
    ),
    (
        "negated-ids-alone",
        BASE + concept(":conditions ((not (robot-at ^id (?r ?o))))"),
        [],
    ),
]


@pytest.mark.parametrize(
    ("source", "expected"),
    [case[1:] for case in KNOWLEDGE_CASES],
    ids=[case[0] for case in KNOWLEDGE_CASES],
)
def test_knowledge_diagnostics(source: str, expected: list[str]) -> None:
    assert sorted(codes(source)) == sorted(expected)


SCENARIO_CASES = [
    ("clean", "", []),
    ("unknown-setting", "\n  :settings ((step-limt 10))", ["E113"]),
    ("setting-out-of-range", "\n  :settings ((step-limit 0))", ["E114"]),
    ("setting-not-a-number", "\n  :settings ((step-limit many))", ["E114"]),
]


@pytest.mark.parametrize(
    ("extra", "expected"),
    [case[1:] for case in SCENARIO_CASES],
    ids=[case[0] for case in SCENARIO_CASES],
)
def test_scenario_settings(extra: str, expected: list[str]) -> None:
    assert codes(BASE + SKILL, SCENARIO.format(extra=extra)) == expected


@pytest.mark.parametrize(
    ("knowledge", "scenario", "expected"),
    [
        (BASE + SKILL, PROBLEM.replace("^id O1 ", "^id R1 "), ["E115", "W209"]),
        (
            BASE + SKILL,
            PROBLEM.replace("(robot-at ^id (R1 O1))", "(robot-at ^id (R1 O7))"),
            ["W209"],
        ),
        (
            BASE + SKILL,
            PROBLEM.replace("(robot-at ^id (R1 O1))", "(robot-atx ^id (R1 O1))"),
            ["E107"],
        ),
        (
            BASE + SKILL,
            PROBLEM.replace("(-0.5 0.5)", "(-0.5 0.5) ^turn-rate (-1.0 1.0)"),
            [],
        ),
        (BASE + SKILL.replace("^move-rate", "^warp"), PROBLEM, ["W204"]),
        (BASE + SKILL.replace("^angle ?a", "^colour ?a"), PROBLEM, ["W202"]),
        (
            BASE + SKILL.replace("(object ^id ?o ^angle ?a)", "(objekt ^id ?o)"),
            PROBLEM,
            ["W203"],
        ),
        (BASE + SKILL, PROBLEM + concept(""), ["W205"]),
        (
            BASE + SKILL,
            PROBLEM
            + concept("")
            + concept("", "(d ^id (?r ?o))").replace(
                ":elements", ":conditions ((c ^id (?r ?o))) :elements"
            ),
            ["W205"],
        ),
    ],
    ids=[
        "duplicate-percept",
        "goal-unknown-entity",
        "goal-unknown-concept",
        "declared-control",
        "undeclared-control",
        "attribute-no-percept-has",
        "type-nothing-mentions",
        "unused-problem-concept",
        "used-problem-concept",
    ],
)
def test_scenario_diagnostics(
    knowledge: str, scenario: str, expected: list[str]
) -> None:
    assert codes(knowledge, scenario) == expected


def test_scenario_warnings_need_a_scenario() -> None:
    source = BASE + SKILL.replace("^move-rate", "^warp").replace(
        "^angle ?a", "^colour ?a"
    )
    assert codes(source) == []


def test_a_type_without_percepts_in_this_scenario_is_not_reported() -> None:
    sensor = concept("", "(held ^id ?s)").replace(
        "(robot ^id ?r) (object ^id ?o ^distance ?d ^angle ?a)",
        "(sensor ^id ?s ^held ?h)",
    )
    assert (
        codes(BASE + SKILL + sensor + sensor.replace("(held", "(carried"), PROBLEM)
        == []
    )


def test_diagnostics_are_sorted_by_file_order_then_position() -> None:
    first = "\n\n\n" + concept(":veracity ?q")
    second = concept(":veracity ?z")
    found = check_documents(documents(first, second))
    assert [(d.span.file, d.span.line) for d in found if d.span] == [
        ("f1.pug", 8),
        ("f2.pug", 5),
    ]
    assert found == check_documents(documents(first, second))


def test_duplicates_are_reported_at_the_second_place_naming_the_first() -> None:
    (found,) = check_documents(documents(BASE + SKILL, SKILL))
    assert found.span is not None and found.span.file == "f2.pug"
    assert found.message.startswith(
        "duplicate skill move-to (first defined at f1.pug:8:5)"
    )


def test_recursion_message_names_the_cycle() -> None:
    source = "(functions ((f ?x) :value (g ?x)) ((g ?x) :value (f ?x)))"
    (found,) = check_documents(documents(source))
    assert "(f calls g calls f)" in found.message
    assert found.severity is Severity.ERROR


def test_unknown_names_suggest_a_close_one() -> None:
    (found,) = check_documents(documents(concept(":veracity (sqr ?d)")))
    assert "(did you mean sqrt?)" in found.message


@pytest.mark.parametrize("path", shipped_files(), ids=lambda p: p.stem)
def test_shipped_files_draw_no_diagnostics(path: Path) -> None:
    assert check_documents(files_documents(read_documents(path))) == []


CLEAN_CASES = [c for c in KNOWLEDGE_CASES if not any(k[0] == "E" for k in c[2])]


@pytest.mark.parametrize(
    "source", [case[1] for case in CLEAN_CASES], ids=[case[0] for case in CLEAN_CASES]
)
def test_knowledge_the_checker_accepts_compiles(source: str) -> None:
    modules = [d.module for d in documents(source)]
    compile_knowledge(modules, declared_parameters(modules))


def test_loading_raises_the_first_error_before_compiling(tmp_path: Path) -> None:
    path = tmp_path / "bad.pug"
    path.write_text(
        concept(":veracity (f ?q)") + SCENARIO.format(extra=""), encoding="utf-8"
    )
    with pytest.raises(PugDefinitionError) as raised:
        load_problem(path)
    assert "unknown function f" in raised.value.message
    assert raised.value.message.endswith("more; run pugu check)")


@pytest.mark.parametrize(
    ("error", "code"),
    [
        (PugSyntaxError("x"), "E001"),
        (PugDefinitionError("x"), "E002"),
        (PugScenarioError("x"), "E003"),
        (PugResourceError("x"), "E004"),
    ],
)
def test_reader_and_builder_errors_have_codes(error: PugError, code: str) -> None:
    assert error_code(error) == code


def test_name_span_points_at_the_name_as_a_token() -> None:
    source = Source("x.pug", "((go-to ?r) :target (go ^id ?r))")
    span = Span(source, 1, 1, 1, len(source.text) + 1)
    found = name_span(span, "go")
    assert (found.col, found.end_col) == (22, 24)


def test_path_between_finds_the_shortest_cycle() -> None:
    graph = {"a": {"b", "c"}, "b": {"a"}, "c": {"b"}}
    assert path_between(graph, "a", "a") == ["a", "b", "a"]
    assert path_between(graph, "b", "c") == ["b", "a", "c"]
    assert path_between({"a": set()}, "a", "a") is None
