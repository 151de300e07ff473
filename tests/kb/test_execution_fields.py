"""The language's execution fields (issue 18): ``:violation`` on motives,
``:noise`` and ``:tolerances`` in problem files, and their checks."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import pugu
from pugu.cli import main
from pugu.domains import resolve
from pugu.errors import PugError
from pugu.execution.violations import constraint_names

KNOWLEDGE = """(concepts ((ok ^id ?r) :elements ((robot ^id ?r ^x ?x)) :veracity 1.0))
(motives
  ((ok ^id ?r) :conditions ((robot ^id ?r ^x ?x)) :function -1.0 :type maintenance)
  ((ok ^id ?r) :conditions ((robot ^id ?r ^x ?x)) :function -0.1 :type maintenance
   :violation {violation}))
(processes
  ((p ?r) :elements ((robot ^id ?r ^x ?x ^v ?v)) :changes ((robot ^id ?r ^x ?v))))
"""


def scenario(folder: Path, violation: str = "nil", extra: str = "") -> Path:
    (folder / "k.pug").write_text(KNOWLEDGE.format(violation=violation))
    path = folder / "s.pug"
    path.write_text(
        '(scenario s :knowledge ("k.pug")\n'
        "  :percepts ((robot ^id R1 ^x 0.0))\n"
        "  :controls ((robot ^v (-1.0 1.0)))\n"
        f"  {extra}\n"
        "  :goals ((ok ^id R1)))\n"
    )
    return path


def test_violation_marks_a_maintenance_motive_a_cost_or_a_constraint(
    tmp_path: Path,
) -> None:
    problem = pugu.load_scenario(str(scenario(tmp_path, "nil")))
    forms = [m.form for m in problem.kb.motives]
    assert [f.violation for f in forms] == [None, False]
    assert [f.is_constraint for f in forms] == [True, False]
    assert constraint_names(problem) == {"ok"}  # the first one still is
    rover = pugu.load_scenario("rover/obstacles")
    assert constraint_names(rover) == {"approaching"}
    vacuum = pugu.load_scenario("vacuum/recharge")
    assert constraint_names(vacuum) == {"blocked", "battery-low"}


@pytest.mark.parametrize("bad", ["maybe", "1.0", "(t)"])
def test_violation_takes_t_or_nil(tmp_path: Path, bad: str) -> None:
    with pytest.raises(PugError, match="expected t or nil"):
        pugu.load_scenario(str(scenario(tmp_path, bad)))


def test_violation_on_an_achievement_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = scenario(tmp_path, "t")
    knowledge = tmp_path / "k.pug"
    text = knowledge.read_text().replace(
        ":function -0.1 :type maintenance", ":function 1.0 :type achievement"
    )
    knowledge.write_text(text)
    assert main(["check", str(path)]) == 1
    out = capsys.readouterr().out
    assert "error[E002]" in out and ":violation on a maintenance motive only" in out


def test_noise_and_tolerances_are_read(tmp_path: Path) -> None:
    extra = ":noise ((robot ^x 0.01 ^v 0.02)) :tolerances ((robot ^x 0.2))"
    problem = pugu.load_scenario(str(scenario(tmp_path, extra=extra)))
    found = problem.files[-1].document.scenario
    assert found is not None
    assert [(n.kind, n.attr, n.value) for n in found.noise] == [
        ("robot", "x", 0.01),
        ("robot", "v", 0.02),
    ]
    assert [(n.attr, n.value) for n in found.tolerances] == [("x", 0.2)]


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (
            ":noise ((robot ^x -0.1))",
            "deviation -0.1: expected a deviation that is not",
        ),
        (":tolerances ((robot ^x 0))", "expected a tolerance that is positive"),
        (":noise ((robot ^x fast))", "expected a deviation (a number)"),
        (":noise ((robot ^x 0.1 ^x 0.2))", "duplicate ^x"),
    ],
)
def test_bad_noise_is_a_definition_error(
    tmp_path: Path, extra: str, message: str
) -> None:
    with pytest.raises(PugError, match=re.escape(message)):
        pugu.load_scenario(str(scenario(tmp_path, extra=extra)))


def test_noise_naming_an_unknown_attribute_is_e119(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    extra = ":noise ((robot ^xx 0.01) (robto ^x 0.1))"
    assert main(["check", str(scenario(tmp_path, extra=extra))]) == 1
    out = capsys.readouterr().out
    assert out.count("error[E120]") == 2
    assert "did you mean x?" in out and "did you mean robot?" in out


def test_the_shipped_vacuum_scenarios_declare_noise() -> None:
    assert main(["check", "--strict", str(resolve("vacuum/recharge"))]) == 0
    problem = pugu.load_scenario("vacuum/doorway")
    found = problem.files[-1].document.scenario
    assert found is not None and {n.kind for n in found.noise} >= {"robot", "door"}
