"""PID gains in the language: read, built, checked and printed (issue 20).

A skill's ``:integral`` and ``:derivative`` fields take clauses shaped like
``:control``'s, whose values are gains (docs/language.md, "PID control").
"""

from __future__ import annotations

from pathlib import Path

import pytest

from pugu.domains import DOMAINS_DIR
from pugu.errors import PugDefinitionError, PugError
from pugu.kb.check import check_documents, error_code
from pugu.kb.load import load_problem
from pugu.lang.build import build_document, form_fields
from pugu.lang.printer import format_file
from pugu.lang.reader import read_text
from pugu.lang.syntax import Num, SkillDef, Var

BASE = """
(parameters (ki 0.2))
(concepts
  ((at ^id (?r ?b))
   :elements ((robot ^id ?r ^x ?x) (buoy ^id ?b ^x ?bx))
   :veracity (- 1.0 (abs (- ?bx ?x)))))
"""

SKILL = """
(skills
  ((hold ?r ?b)
   :elements ((robot ^id ?r ^x ?x) (buoy ^id ?b ^x ?bx))
   :control ((robot ^id ?r ^thrust (* 1.0 $MISMATCH)))
   {gains}
   :target (at ^id (?r ?b))))
"""


def skill(gains: str) -> str:
    return BASE + SKILL.format(gains=gains)


def diagnostics(text: str) -> list[tuple[str, str]]:
    document = build_document(read_text(text, "k.pug"))
    return [(d.code, d.message) for d in check_documents([document])]


def test_gains_build_into_the_skill_record() -> None:
    text = skill(
        ":integral ((robot ^id ?r ^thrust $ki))"
        " :derivative ((robot ^id ?r ^thrust 0.5))"
    )
    built = build_document(read_text(text, "k.pug")).module.skills[0]
    assert isinstance(built, SkillDef)
    (integral,) = built.integral
    assert (integral.kind, integral.ident) == ("robot", Var("r", None))  # type: ignore[arg-type]
    assert [attr for attr, _ in integral.values] == ["thrust"]
    assert built.derivative[0].values == (("thrust", Num(0.5, None)),)  # type: ignore[arg-type]
    assert diagnostics(text) == []


def test_a_skill_without_gains_builds_as_before() -> None:
    built = build_document(read_text(skill(""), "k.pug")).module.skills[0]
    assert built.integral == () and built.derivative == ()


def test_the_skill_form_accepts_the_gain_fields() -> None:
    assert form_fields()["skill"] == (
        "elements",
        "conditions",
        "binds",
        "tests",
        "control",
        "integral",
        "derivative",
        "target",
    )
    assert "integral" not in form_fields()["process"]


def test_fmt_round_trips_gains() -> None:
    messy = skill(
        ":integral\n   ((robot   ^id ?r\n ^thrust (* $ki\n 1.0)))  ; note\n"
        " :derivative ((robot ^id ?r ^thrust 0.5))"
    )
    printed = format_file(read_text(messy, "k.pug"))
    assert ":integral ((robot ^id ?r ^thrust (* $ki 1.0)))  ; note" in printed
    again = format_file(read_text(printed, "k.pug"))
    assert again == printed
    before = build_document(read_text(messy, "k.pug"))
    after = build_document(read_text(printed, "k.pug"))
    assert before.module == after.module


def test_the_shipped_pid_domain_is_canonical() -> None:
    for path in (
        DOMAINS_DIR / "mooring" / "mooring.pug",
        DOMAINS_DIR / "mooring" / "scenarios" / "hold-pid.pug",
    ):
        text = path.read_text(encoding="utf-8")
        assert format_file(read_text(text, str(path))) == text


@pytest.mark.parametrize(
    ("gains", "message"),
    [
        (":integral 0.2", "expected a list"),
        (":integral ((robot ^thrust 0.2))", "has no ^id"),
        (":derivative ((robot ^id ?r))", "sets no attribute"),
        (":integral () :integral ()", "duplicate field :integral"),
        (":gain ((robot ^id ?r ^thrust 0.2))", "unknown field :gain"),
    ],
)
def test_malformed_gains_are_definition_errors(gains: str, message: str) -> None:
    with pytest.raises(PugDefinitionError) as caught:
        build_document(read_text(skill(gains), "k.pug"))
    assert message in caught.value.message
    assert "expected" in caught.value.message
    assert caught.value.span is not None
    assert error_code(caught.value) == "E002"


def test_a_process_has_no_gains() -> None:
    text = (
        "(processes ((p ?r) :elements ((robot ^id ?r))"
        " :changes ((robot ^id ?r ^x 1.0)) :integral ()))"
    )
    with pytest.raises(PugDefinitionError, match="unknown field :integral"):
        build_document(read_text(text, "k.pug"))


@pytest.mark.parametrize(
    ("gains", "code", "words"),
    [
        (":integral ((robot ^id ?r ^speed 0.2))", "E119", ":integral gain for ^speed"),
        (
            ":derivative ((buoy ^id ?b ^thrust 0.2))",
            "E119",
            "which its :control does not set",
        ),
        (
            ":integral ((robot ^id ?r ^thrust 0.2) (robot ^id ?r ^thrust 0.1))",
            "E119",
            "second :integral gain for ^thrust",
        ),
        (
            ":integral ((robot ^id ?r ^thrust (* 0.2 $MISMATCH)))",
            "E109",
            "$MISMATCH in :integral",
        ),
        (
            ":derivative ((robot ^id ?r ^thrust ?nothing))",
            "E101",
            "?nothing in :derivative",
        ),
        (":integral ((robot ^id ?r ^thrust $kj))", "E110", "unknown parameter $kj"),
        (":integral ((robot ^id ?r ^thrust (+ low 1.0)))", "E111", "low"),
    ],
)
def test_bad_gains_are_check_errors(gains: str, code: str, words: str) -> None:
    found = [d for d in diagnostics(skill(gains)) if d[0].startswith("E")]
    assert [c for c, _ in found] == [code], found
    assert words in found[0][1]
    assert "expected" in found[0][1]


def test_a_parameter_used_only_in_a_gain_is_used() -> None:
    unused = diagnostics(skill(""))
    assert "W207" in [c for c, _ in unused]  # $ki unused without the gain
    used = diagnostics(skill(":integral ((robot ^id ?r ^thrust $ki))"))
    assert used == []


def test_check_errors_stop_loading(tmp_path: Path) -> None:
    path = tmp_path / "k.pug"
    path.write_text(
        skill(":integral ((robot ^id ?r ^speed 0.2))")
        + "(scenario s :percepts ((robot ^id R ^x 0.0) (buoy ^id B ^x 1.0))"
        " :controls ((robot ^thrust (-1.0 1.0))) :goals ((at ^id (R B))))",
        encoding="utf-8",
    )
    with pytest.raises(PugError, match="E119|:integral gain for"):
        load_problem(path)
