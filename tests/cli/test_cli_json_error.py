"""``--json`` on an error, and where ``pugu check --json``'s diagnostics end.

A command given ``--json`` that fails prints its message on standard error,
as without it, and one ``error`` object on standard output; its exit code is
unchanged (issue 24).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from pugu.cli import main


def run(capsys: pytest.CaptureFixture[str], args: list[str]) -> tuple[int, str, str]:
    capsys.readouterr()
    code = main(args)
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return code, out, err


@pytest.mark.parametrize(
    ("args", "code", "error_code", "line"),
    [
        (["plan", "rover/obstacels"], 2, "E003", None),
        (["plan", "rover/navigation", "--set", "max_solutions=2"], 2, "E003", None),
        (
            ["simulate", "rover/obstacles", "--intention", "(move-to R1 O9)"],
            2,
            "E003",
            None,
        ),
        (["plan", "rover/navigation", "--bogus"], 2, None, None),
        (["plan", "rover/selection", "--set", "max-depth=1"], 3, "E004", 5),
    ],
)
def test_json_on_an_error_prints_one_error_object(
    args: list[str],
    code: int,
    error_code: str | None,
    line: int | None,
    capsys: pytest.CaptureFixture[str],
) -> None:
    plain, plain_out, plain_err = run(capsys, args)
    found, out, err = run(capsys, [*args, "--json"])
    assert found == plain == code and plain_out == ""
    assert err == plain_err  # the message on standard error is unchanged
    error: dict[str, Any] = json.loads(out)["error"]
    assert set(error) == {"message", "file", "line", "column", "code"}
    assert error["code"] == error_code and error["line"] == line
    assert error["message"] and error["message"] in err


def test_a_located_error_gives_its_file_line_and_column(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.pug"
    path.write_text(
        "(concepts ((at ^id ?x) :elements ((robot ^id ?x))))\n"
        "(scenario bad :percepts ((robot ^id R1)) :goals ((tat ^id R1)))\n",
        encoding="utf-8",
    )
    code, out, _ = run(capsys, ["plan", str(path), "--json"])
    error = json.loads(out)["error"]
    assert code == 2
    assert (error["line"], error["column"], error["code"]) == (2, 51, "E107")
    assert error["file"] == str(path) and "(did you mean at?)" in error["message"]


def test_check_json_gives_end_line_and_end_column(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "bad.pug"
    text = "(concepts ((at ^id ?x) :elements ((robot ^id ?x)) :veracty 1.0))\n"
    path.write_text(text, encoding="utf-8")
    _, out, _ = run(capsys, ["check", str(path), "--json"])
    (diagnostic,) = json.loads(out)["diagnostics"]
    assert diagnostic["line"] == diagnostic["end_line"] == 1
    column = text.index(":veracty") + 1
    assert (diagnostic["column"], diagnostic["end_column"]) == (column, column + 8)
    assert "(did you mean :veracity?)" in diagnostic["message"]
