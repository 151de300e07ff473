"""docs/tutorial.md works as written: its files, commands and Python, in order.

The tutorial is walked from top to bottom in an empty folder. A fenced block
after a ``<!-- file: NAME -->`` line is saved as NAME; each line of a ``sh``
block that starts with ``pugu`` runs through `pugu.cli.main`, and must exit
with the code its comment documents (``# exit 1: ...``), 0 otherwise; a
trailing ``> FILE`` saves the command's output; ``python`` blocks run in one
namespace.
"""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

from pugu.cli import main

TUTORIAL = Path(__file__).resolve().parents[2] / "docs" / "tutorial.md"
BLOCK = re.compile(
    r"(?:<!-- file: (?P<file>[\w.-]+) -->\n)?```(?P<lang>[\w-]*)\n(?P<body>.*?)```",
    re.S,
)
EXIT = re.compile(r"#.*?\bexit\s+(\d+)")


def expected_exit(line: str) -> int:
    """The exit code a command line's comment documents, 0 if none."""
    found = EXIT.search(line)
    return int(found.group(1)) if found else 0


def run_command(line: str, capsys: pytest.CaptureFixture[str]) -> tuple[int, str]:
    """Run one ``pugu ...`` line; return its exit code and what it printed."""
    args = shlex.split(line, comments=True)[1:]
    target = None
    if len(args) >= 2 and args[-2] == ">":
        target = Path(args[-1])
        args = args[:-2]
    capsys.readouterr()
    code = main(args)
    out, err = capsys.readouterr()
    if target is not None:
        target.write_text(out, encoding="utf-8")
    return code, out + err


def test_tutorial_files_commands_and_python_work_in_order(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    namespace: dict[str, object] = {}
    commands = 0
    for block in BLOCK.finditer(TUTORIAL.read_text(encoding="utf-8")):
        body = block.group("body")
        if block.group("file"):
            Path(block.group("file")).write_text(body, encoding="utf-8")
        elif block.group("lang") == "sh":
            for line in body.splitlines():
                if line.startswith("pugu "):
                    code, output = run_command(line, capsys)
                    assert code == expected_exit(line), f"{line}\n{output}"
                    assert "Traceback" not in output
                    commands += 1
        elif block.group("lang") == "python":
            exec(compile(body, str(TUTORIAL), "exec"), namespace)
    assert commands >= 10
    assert (tmp_path / "hallway.jsonl").is_file()
    assert (tmp_path / "hallway.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_saved_copy_of_the_knowledge_is_the_shipped_file(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    assert run_command("pugu fmt vacuum/vacuum > vacuum.pug", capsys)[0] == 0
    shipped = Path(__file__).resolve().parents[2] / "pugu/domains/vacuum/vacuum.pug"
    assert (tmp_path / "vacuum.pug").read_text(encoding="utf-8") == shipped.read_text(
        encoding="utf-8"
    )


def test_exit_codes_are_read_from_comments() -> None:
    assert expected_exit("pugu check broken.pug    # exit 1: an error") == 1
    assert expected_exit('pugu simulate x --intention "(a b)"') == 0
    assert expected_exit("pugu plan x  # 33 states") == 0
