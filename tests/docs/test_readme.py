"""Every ``pugu`` command in README.md runs as documented.

The README is read at test time, so commands added to it are tested too.
Each line of a fenced code block that starts with ``pugu `` runs through
`pugu.cli.main` in an empty folder (so files such as ``run.jsonl`` are
written there), and must exit 0 unless its comment documents another code
(``# exit 1: ...``). A path argument relative to the repository root (such
as ``pugu/domains/rover/rover.pug``) is copied into the folder first.
"""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest

from pugu.cli import main

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
FENCE = re.compile(r"```[^\n]*\n(.*?)```", re.S)
EXIT = re.compile(r"#.*?\bexit\s+(\d+)")


def readme_commands() -> list[str]:
    """The ``pugu ...`` lines of the README's code blocks, in order."""
    text = README.read_text(encoding="utf-8")
    return [
        line.strip()
        for block in FENCE.findall(text)
        for line in block.splitlines()
        if line.strip().startswith("pugu ")
    ]


def expected_exit(line: str) -> int:
    """The exit code a command line's comment documents, 0 if none."""
    found = EXIT.search(line)
    return int(found.group(1)) if found else 0


def copy_repository_paths(args: list[str], folder: Path) -> None:
    """Copy the arguments that name files of the repository into `folder`."""
    for arg in args:
        if arg.startswith("-") or Path(arg).is_absolute() or ".." in Path(arg).parts:
            continue
        source = ROOT / arg
        if source.is_file() and "/" in arg and not (folder / arg).exists():
            (folder / arg).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(source, folder / arg)


COMMANDS = readme_commands()


def test_readme_has_commands() -> None:
    assert len(COMMANDS) >= 5


@pytest.mark.parametrize("line", COMMANDS, ids=lambda line: line.split(" #")[0].strip())
def test_readme_command_exits_as_documented(
    line: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    args = shlex.split(line, comments=True)[1:]
    copy_repository_paths(args, tmp_path)
    code = main(args)
    out, err = capsys.readouterr()
    assert code == expected_exit(line), f"{line}\n{out[-2000:]}\n{err[-2000:]}"
    assert "Traceback" not in out + err
