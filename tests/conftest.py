"""Shared test configuration: command-line options and fixtures."""

from __future__ import annotations

import hashlib
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from pugu import cycle
from pugu.fast.simulation import Runner


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-golden",
        action="store_true",
        default=False,
        help="Rewrite golden files (tests/**/*.expected, golden/*.txt) from output.",
    )
    parser.addoption(
        "--runslow",
        action="store_true",
        default=False,
        help="Also run tests marked slow (as does PUGU_SLOW=1).",
    )


def pytest_collection_modifyitems(
    config: pytest.Config, items: list[pytest.Item]
) -> None:
    """Skip ``@pytest.mark.slow`` tests unless ``--runslow`` or ``PUGU_SLOW=1``."""
    if config.getoption("--runslow") or os.environ.get("PUGU_SLOW") == "1":
        return
    skip = pytest.mark.skip(reason="slow: run with --runslow or PUGU_SLOW=1")
    for item in items:
        if "slow" in item.keywords:
            item.add_marker(skip)


@pytest.fixture
def update_golden(request: pytest.FixtureRequest) -> bool:
    """Whether this run rewrites golden files instead of comparing with them."""
    return bool(request.config.getoption("--update-golden"))


@pytest.fixture(scope="session")
def valid_traces() -> set[str]:
    """Content hashes of the trace files already found valid in this session."""
    return set()


@pytest.fixture(autouse=True)
def traces_follow_the_schema(
    request: pytest.FixtureRequest, valid_traces: set[str]
) -> Iterator[None]:
    """Every ``*.jsonl`` file a test leaves in its ``tmp_path`` is a valid trace.

    Each line must validate against the shipped trace schema
    (``pugu/trace/schema.json``); a test that writes a broken trace on
    purpose names it otherwise. Only tests that use ``tmp_path`` are checked,
    and a file with the same bytes as one already checked is not checked again.
    """
    if "tmp_path" not in request.fixturenames:
        yield
        return
    folder: Path = request.getfixturevalue("tmp_path")
    yield
    from pugu.trace.schema import check_trace_file

    problems: list[str] = []
    for path in sorted(folder.rglob("*.jsonl")):
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        if digest in valid_traces:
            continue
        found = [f"{path.name}:{n}: {p}" for n, p in check_trace_file(path)]
        problems += found
        if not found:
            valid_traces.add(digest)
    assert not problems, "traces that do not follow the schema:\n" + "\n".join(
        problems[:20]
    )


@pytest.fixture
def general_cycles(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """The step of every cycle run by the reference (`cycle.reference_cycle`)."""
    calls: list[int] = []
    real = cycle.reference_cycle

    def counted(*args: Any) -> Any:
        calls.append(args[2])
        return real(*args)

    monkeypatch.setattr(cycle, "reference_cycle", counted)
    return calls


@pytest.fixture
def loop_starts(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """The step at which each run of the fast tier's loop (`Runner.run`) starts."""
    starts: list[int] = []
    real = Runner.run

    def counted(self: Runner, state: Any, index: int, *rest: Any) -> Any:
        starts.append(index)
        return real(self, state, index, *rest)

    monkeypatch.setattr(Runner, "run", counted)
    return starts
