"""The checker's gaps of issue 24, through the command line.

A skill target variable that is no parameter (W214) has its code in
``pugu check`` and at run time; entities named as attribute values are no
unknown entities (W209); a file's structural errors are all reported, not
just the first; a misspelt changed attribute fails ``check --strict``
(W212). The messages themselves are golden data in
``tests/lang/data/bad/``.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import misspelt_vacuum, rover_copy

from pugu.cli import main


def run(capsys: pytest.CaptureFixture[str], args: list[str]) -> tuple[int, str, str]:
    capsys.readouterr()
    code = main(args)
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return code, out, err


def test_check_strict_fails_on_a_misspelt_changed_attribute(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = str(misspelt_vacuum(tmp_path))
    code, out, _ = run(capsys, ["check", "--strict", path])
    assert code == 1 and "warning[W212]" in out and "(did you mean battery?)" in out
    assert run(capsys, ["check", path])[0] == 0


def test_a_target_variable_that_is_no_parameter_has_a_code_everywhere(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = rover_copy(tmp_path, "navigation")
    rover = tmp_path / "rover.pug"
    text = rover.read_text(encoding="utf-8")
    rover.write_text(
        text.replace("((move-to ?r ?o)", "((move-to ?r)", 1), encoding="utf-8"
    )
    code, out, _ = run(capsys, ["check", "--strict", str(path)])
    assert code == 1 and "warning[W214]" in out
    args = ["simulate", str(path), "--intention", "(move-to R1)", "--json"]
    code, out, err = run(capsys, args)
    assert code == 2 and "W214" in err
    assert json.loads(out)["error"]["code"] == "W214"


def test_goal_entities_named_as_attribute_values_draw_no_w209(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "links.pug"
    path.write_text(
        "(concepts ((linked ^id (?l ?n)) :elements ((link ^id ?l ^from ?n))))\n"
        "(scenario links :percepts ((link ^id L1 ^from N1))\n"
        "  :goals ((linked ^id (L1 N1)) (linked ^id (L1 N7))))\n",
        encoding="utf-8",
    )
    _, out, _ = run(capsys, ["check", str(path)])
    assert out.count("W209") == 1 and "names N7" in out and "names N1" not in out


def test_every_structural_error_of_a_file_is_reported(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "two.pug"
    path.write_text(
        "(motives ((a ^id ?x) :function 1.0) ((b ^id ?x) :function 1.0))\n"
        "(skills ((s ?x) :target (a ^id ?x) :veracty 1))\n",
        encoding="utf-8",
    )
    code, out, _ = run(capsys, ["check", str(path)])
    assert code == 1
    assert out.count("error[E002]") == 3 and "(did you mean" not in out.split("\n")[0]
    # loading still stops at the first
    code, _, err = run(capsys, ["infer", str(path)])
    assert code == 2 and err.count("error") == 1


def test_a_misspelt_section_has_a_near_miss(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "sections.pug"
    path.write_text("(concept ((at ^id ?x) :elements ((robot ^id ?x))))\n")
    code, out, _ = run(capsys, ["check", str(path)])
    assert code == 1 and "unknown section 'concept'" in out
    assert "(did you mean concepts?)" in out
