"""``pugu check``: output, summary, JSON and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pugu.cli import check as check_module
from pugu.cli import main
from pugu.cli.options import SCHEMA_VERSION
from pugu.domains import shipped_files

KNOWLEDGE = """
(functions ((unused ?x) :value ?x))
(concepts
  ((robot-at ^id (?r ?o) ^distance ?d)
   :elements ((robot ^id ?r) (object ^id ?o ^distance ?d))
   :veracity (- 1.0 (/ ?d 10.0))))
"""
"""A knowledge file with one warning (an unused function)."""

PROBLEM = """
(scenario {name}
  :knowledge ("k.pug")
  :percepts ((robot ^id R1) (object ^id O1 ^distance 2.0))
  :goals (({goal} ^id (R1 O1))))
"""


@pytest.fixture
def folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    (tmp_path / "k.pug").write_text(KNOWLEDGE, encoding="utf-8")
    for name, goal in (("p1", "robot-at"), ("p2", "robot-at"), ("bad", "robot-near")):
        text = PROBLEM.format(name=name, goal=goal)
        (tmp_path / f"{name}.pug").write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str]:
    code = main(["check", *args])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out


def test_every_shipped_file_is_clean_even_when_strict(
    capsys: pytest.CaptureFixture[str],
) -> None:
    paths = [str(path) for path in shipped_files()]
    code, out = run(capsys, "--strict", *paths)
    assert code == 0
    assert out == f"ok: {len(paths)} files, no problems\n"


def test_shipped_names_resolve(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run(capsys, "rover/navigation")
    assert (code, out) == (0, "ok: 2 files, no problems\n")


def test_warnings_alone_exit_zero_unless_strict(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out = run(capsys, "p1.pug")
    assert code == 0
    assert "warning[W206]: function unused is never called" in out
    assert out.endswith("0 errors, 1 warning in 2 files\n")
    assert run(capsys, "--strict", "p1.pug")[0] == 1


def test_a_shared_knowledge_file_is_reported_once(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out = run(capsys, "p1.pug", "p2.pug", "k.pug")
    assert out.count("W206") == 1
    assert out.endswith("0 errors, 1 warning in 3 files\n")


def test_errors_exit_one_and_every_file_is_checked(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out = run(capsys, "bad.pug", "p1.pug")
    assert code == 1
    assert "bad.pug:5:12: error[E107]: unknown concept robot-near" in out
    assert out.endswith("1 error, 1 warning in 3 files\n")


def test_a_missing_file_exits_two_and_the_others_are_still_checked(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out = run(capsys, "nowhere.pug", "bad.pug")
    assert code == 2
    assert "error[E003]: no such file or shipped scenario: 'nowhere.pug'" in out
    assert "error[E107]" in out


def test_a_syntax_error_is_a_problem_found(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    Path("open.pug").write_text("(concepts\n", encoding="utf-8")
    code, out = run(capsys, "open.pug")
    assert code == 1
    assert out.startswith("open.pug:1:1: error[E001]: unclosed list")


def test_a_resource_limit_exits_three(
    folder: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    Path("deep.pug").write_text("(" * 5000, encoding="utf-8")
    code, out = run(capsys, "deep.pug", "p1.pug")
    assert code == 3
    assert "error[E004]: lists nested too deeply" in out


def test_running_out_of_stack_is_reported_not_raised(
    folder: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    def overflow(*args: object) -> None:
        raise RecursionError

    monkeypatch.setattr(check_module, "read_documents", overflow)
    code, out = run(capsys, "p1.pug")
    assert code == 3
    assert "error[E004]: p1.pug: expressions nested too deeply" in out


def test_json_output(folder: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run(capsys, "--json", "bad.pug")
    body = json.loads(out)
    assert code == 1
    assert body["schema_version"] == SCHEMA_VERSION
    assert (body["errors"], body["warnings"]) == (1, 1)
    first = body["diagnostics"][0]
    assert set(first) == {
        *("file", "line", "column", "end_line", "end_column"),
        *("severity", "code", "message"),
    }
    assert first["code"] == "W206" and first["severity"] == "warning"
    assert first["file"].endswith("k.pug")


def test_json_output_when_clean(capsys: pytest.CaptureFixture[str]) -> None:
    code, out = run(capsys, "--json", "rover/obstacles")
    body = json.loads(out)
    assert (code, body["diagnostics"], body["errors"], body["warnings"]) == (
        0,
        [],
        0,
        0,
    )


def test_help_documents_the_exit_codes(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check", "--help"]) == 0
    help_text = " ".join(capsys.readouterr().out.split())
    for phrase in ("0 no errors", "1 problems found", "2 a file", "3 a file"):
        assert phrase in help_text


def test_no_file_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["check"]) == 2
