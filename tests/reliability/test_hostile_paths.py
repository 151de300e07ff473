"""Hostile paths and a failing standard output are bad input, never a bug.

A path the operating system refuses (a name longer than the file-name
limit, a missing folder, a file where a folder should be, a folder where
nothing can be created) is bad input for every command: exit 2, a message
naming the path and the reason, never "internal error". A standard output
that cannot be written (a full device, a pipe whose reader has gone) ends
the run with one line on standard error and exit 74 or 141, never a
traceback, not even Python's "Exception ignored" at exit.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from pugu.cli import main
from pugu.domains import DOMAINS_DIR
from pugu.sweep.store import open_store

ROVER = DOMAINS_DIR / "rover"
LONG = "a" * 300  # longer than any file system's name limit (255 bytes)
SWEEP = """name = "tiny"
job = "plan"
scenarios = ["rover/navigation"]
seeds = [0]
"""


def _sweep(folder: Path) -> Path:
    spec = folder / "tiny.toml"
    spec.write_text(SWEEP, encoding="utf-8")
    return spec


def _bad_input(args: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    code = main(args)
    err = capsys.readouterr().err
    assert "internal error" not in err
    assert code == 2, err
    return err


COMMANDS = [
    ["check", LONG],
    ["fmt", LONG],
    ["infer", LONG],
    ["plan", LONG],
    ["simulate", LONG, "--intention", "(move-to R1 O1)"],
    ["sweep", LONG],
    ["sweep", "report", LONG],
    ["plot", LONG],
    ["run", LONG],
    ["evaluate", LONG],
    ["explain", LONG],
    ["plan", f"{LONG}.pug"],
    ["view", LONG, "--export", "page.html"],
    ["view", f"{LONG}.jsonl", "--export", "page.html"],
    ["view", "rover/navigation", "--export", f"{LONG}.html"],
]


@pytest.mark.parametrize("args", COMMANDS, ids=lambda a: " ".join(a)[:24])
def test_a_name_longer_than_the_limit_is_bad_input(
    args: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    err = _bad_input(args, capsys)
    assert LONG in err
    assert "too long" in err.lower()


@pytest.mark.parametrize(
    ("trace", "reason"),
    [
        ("nodir/run.jsonl", "no such folder 'nodir'"),
        ("/proc/version", "cannot create version.part in '/proc'"),
        ("FILE/inside-a-file.jsonl", "FILE' is not a folder"),
        (f"{LONG}.jsonl", "too long"),
    ],
)
def test_a_trace_that_cannot_be_written_is_bad_input(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    trace: str,
    reason: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "FILE").write_text("a file\n")
    err = _bad_input(["plan", "rover/navigation", "--trace", trace], capsys)
    assert f"cannot write {trace}" in err
    assert reason in err


def test_a_database_in_a_missing_folder_is_named_as_such(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = _sweep(tmp_path)
    db = tmp_path / "nodir" / "x.sqlite"
    err = _bad_input(["sweep", "run", str(spec), "--db", str(db)], capsys)
    assert f"cannot write {db}: no such folder" in err
    assert "not a pugu sweep database" not in err


def test_a_picture_in_a_missing_folder_says_so_as_before(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "nodir" / "x.png"
    err = _bad_input(["plot", "rover/navigation", "-o", str(out)], capsys)
    assert f"cannot write {out}: no such folder" in err


# Standard output that fails.


def _output_commands(folder: Path) -> list[list[str]]:
    db = folder / "cells.sqlite"
    with open_store(db, create=True):
        pass
    trace = folder / "nav.jsonl"
    assert main(["plan", "rover/navigation", "--trace", str(trace)]) == 0
    return [
        ["--version"],
        ["--help"],
        ["list"],
        ["check", str(ROVER / "rover.pug")],
        ["fmt", str(ROVER / "rover.pug")],
        ["infer", "rover/navigation"],
        ["simulate", "rover/navigation", "--intention", "(move-to R1 O1)"],
        ["plan", "rover/obstacles"],
        ["plan", "rover/obstacles", "--json"],
        ["explain", str(trace)],
        ["sweep", "report", str(db)],
        ["run", "rover/navigation"],
        ["evaluate", "rover/navigation", "--runs", "1"],
        ["plot", "rover/navigation", "-o", str(folder / "nav.png")],
        ["demo", "--out", str(folder / "demo")],
    ]


def _pugu(args: list[str], stdout: int, cwd: Path) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "pugu", *args],
        stdout=stdout,
        stderr=subprocess.PIPE,
        cwd=cwd,
    )


def _clean(err: str) -> None:
    assert "Traceback" not in err, err
    assert "Exception ignored" not in err, err
    assert "internal error" not in err, err
    # one line besides those naming the files written (`wrote PATH (KIND)`)
    said = [line for line in err.strip().splitlines() if not line.startswith("wrote ")]
    assert len(said) == 1, err


def _full_device() -> int:
    """A descriptor on /dev/full (never creating a file there)."""
    if not stat.S_ISCHR(os.stat("/dev/full").st_mode):
        pytest.skip("/dev/full is not the full device on this machine")
    return os.open("/dev/full", os.O_WRONLY)


def test_every_command_says_when_standard_output_fails(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    commands = _output_commands(tmp_path)
    capsys.readouterr()
    for args in commands:
        full = _full_device()
        try:
            process = _pugu(args, full, tmp_path)
            _, raw = process.communicate(timeout=120)
        finally:
            os.close(full)
        err = raw.decode()
        _clean(err)
        assert process.returncode == 74, (args, err)
        assert "pugu: cannot write standard output: No space left on device" in err

        process = _pugu(args, subprocess.PIPE, tmp_path)
        assert process.stdout is not None
        process.stdout.close()  # the reader goes before the first line
        _, raw = process.communicate(timeout=120)
        err = raw.decode()
        _clean(err)
        assert process.returncode == 141, (args, err)
        assert "pugu: cannot write standard output: Broken pipe" in err


def test_output_cut_off_by_head_leaves_one_line(tmp_path: Path) -> None:
    command = f"{sys.executable} -m pugu plan rover/obstacles --detail | head -c1"
    done = subprocess.run(
        ["bash", "-o", "pipefail", "-c", command],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        check=False,
    )
    assert done.stdout == "r" or len(done.stdout) == 1
    assert "Traceback" not in done.stderr
    assert "Exception ignored" not in done.stderr
    assert done.returncode in (0, 141), done.stderr
