"""SIGINT and SIGTERM: exit 130 or 143, a message, and a closed trace.

A subprocess plans a scene whose simulations never end on their own (a
target 100 km away and a huge step limit); once its trace has begun, it is
sent a signal. The run must stop with the shell's exit code for the signal,
say so on stderr, and leave a complete trace: renamed from ``FILE.part`` to
FILE, its last line a ``run_finished`` event.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from helpers import FAR

from pugu.domains import DOMAINS_DIR

ROVER = DOMAINS_DIR / "rover" / "rover.pug"


def _start(folder: Path) -> tuple[subprocess.Popen[str], Path]:
    problem = folder / "far.pug"
    problem.write_text(FAR.format(rover=ROVER), encoding="utf-8")
    trace = folder / "run.jsonl"
    command = [sys.executable, "-m", "pugu", "plan", str(problem)]
    command += ["--set", "step-limit=100000000", "--trace", str(trace)]
    command += ["--trace-level", "plan"]
    process = subprocess.Popen(
        command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    partial = trace.with_name(trace.name + ".part")
    deadline = time.monotonic() + 60
    while not (partial.exists() and partial.stat().st_size > 0):
        assert process.poll() is None, process.communicate()
        assert time.monotonic() < deadline, "the run never started its trace"
        time.sleep(0.05)
    time.sleep(0.3)  # well inside the first simulation
    return process, trace


def _stop(process: subprocess.Popen[str], *signals: int) -> tuple[int, str]:
    for number in signals:
        process.send_signal(number)
        time.sleep(0.05)
    _, err = process.communicate(timeout=60)
    return process.returncode, err


def _last_event(trace: Path) -> dict[str, object]:
    assert trace.exists(), "the trace was not closed and renamed"
    assert not trace.with_name(trace.name + ".part").exists()
    lines = trace.read_text(encoding="utf-8").splitlines()
    events = [json.loads(line) for line in lines]  # every line whole
    assert events[0]["event"] == "run_started"
    assert [e["event"] for e in events].count("run_finished") == 1
    last: dict[str, object] = events[-1]
    return last


@pytest.mark.parametrize(
    ("number", "code", "name"),
    [(signal.SIGINT, 130, "SIGINT"), (signal.SIGTERM, 143, "SIGTERM")],
)
def test_a_signal_stops_the_run_and_closes_the_trace(
    tmp_path: Path, number: int, code: int, name: str
) -> None:
    process, trace = _start(tmp_path)
    returncode, err = _stop(process, number)
    assert returncode == code
    assert f"pugu: interrupted by {name}; the run was stopped" in err
    assert "Traceback" not in err
    last = _last_event(trace)
    assert last["event"] == "run_finished"
    assert last["status"] in ("interrupted", "error")
    assert last["stats"] == {"error": f"interrupted by {name}"}


def test_a_second_signal_while_stopping_is_ignored(tmp_path: Path) -> None:
    process, trace = _start(tmp_path)
    returncode, err = _stop(process, signal.SIGTERM, signal.SIGINT, signal.SIGTERM)
    assert returncode == 143
    assert err.count("interrupted by") == 1
    assert _last_event(trace)["event"] == "run_finished"


def test_an_interrupted_trace_says_interrupted(tmp_path: Path) -> None:
    process, trace = _start(tmp_path)
    _stop(process, signal.SIGINT)
    assert _last_event(trace)["status"] == "interrupted"


def test_a_killed_run_leaves_no_trace_file_and_only_whole_lines(
    tmp_path: Path,
) -> None:
    process, trace = _start(tmp_path)
    process.kill()
    process.communicate(timeout=60)
    assert not trace.exists()
    partial = trace.with_name(trace.name + ".part")
    lines = partial.read_text(encoding="utf-8").splitlines()
    events = [json.loads(line) for line in lines]
    assert events[0]["event"] == "run_started"
    assert all(e["event"] != "run_finished" for e in events)
    assert os.path.getsize(partial) == sum(len(line) + 1 for line in lines)


def test_a_stop_wrapped_by_class_creation_is_a_stop_not_a_bug(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """Python 3.11 wraps a signal's exception raised while a late import makes
    a class in a RuntimeError ("Error calling __set_name__"): still a stop."""
    import pugu.cli.infer as infer_module
    from pugu.cli import main
    from pugu.errors import PugInterrupted

    def stopped(*args: object, **kwargs: object) -> None:
        try:
            raise PugInterrupted(signal.SIGTERM, "SIGTERM")
        except PugInterrupted as stop:
            raise RuntimeError("Error calling __set_name__ on 'Field'") from stop

    monkeypatch.setattr(infer_module, "load", stopped)
    code = main(["infer", "rover/navigation"])
    err = capsys.readouterr().err
    assert code == 143 and "internal error" not in err and "SIGTERM" in err
