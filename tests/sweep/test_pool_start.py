"""A stop while a sweep starts a worker waits for the worker to be started.

Found as a rare failure of tests/reliability/test_interrupt_anywhere.py: a
SIGINT that lands while the pool starts a spawned worker ended the sweep
before the worker had its start-up data, and the worker printed the
traceback of its broken read. `pugu.start.signals_deferred` holds the
signal for the moment of the start; `LocalPool` starts each worker in it.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
from collections.abc import Iterator
from multiprocessing.process import BaseProcess
from types import FrameType

import pytest

from pugu.start import signals_deferred
from pugu.sweep.pool import LocalPool


class Stop(Exception):
    """What the test's handler raises, as pugu's run handler raises its own."""


@pytest.fixture
def raising() -> Iterator[list[int]]:
    """SIGINT and SIGTERM raise `Stop`; the numbers received are listed."""
    got: list[int] = []

    def handler(signum: int, frame: FrameType | None) -> None:
        got.append(signum)
        raise Stop

    previous = [signal.signal(n, handler) for n in (signal.SIGINT, signal.SIGTERM)]
    yield got
    for number, old in zip((signal.SIGINT, signal.SIGTERM), previous, strict=True):
        signal.signal(number, old)


def test_a_signal_in_the_block_is_delivered_after_it(raising: list[int]) -> None:
    done: list[str] = []
    with pytest.raises(Stop), signals_deferred():
        os.kill(os.getpid(), signal.SIGTERM)
        os.kill(os.getpid(), signal.SIGINT)  # only the first is delivered again
        done.append("rest of the block")
    assert done == ["rest of the block"] and raising == [signal.SIGTERM]


def test_without_a_signal_the_handlers_are_as_before(raising: list[int]) -> None:
    before = signal.getsignal(signal.SIGINT)
    with signals_deferred():
        pass
    assert signal.getsignal(signal.SIGINT) is before and raising == []


def test_a_stop_while_a_worker_starts_comes_once_it_is_listed(
    raising: list[int], monkeypatch: pytest.MonkeyPatch
) -> None:
    pool = LocalPool(1)
    process_type = multiprocessing.get_context("spawn").Process
    real_start = process_type.start

    def start(self: BaseProcess) -> None:
        os.kill(os.getpid(), signal.SIGINT)  # in the middle of the start
        real_start(self)

    monkeypatch.setattr(process_type, "start", start)
    try:
        with pytest.raises(Stop):
            pool.submit(os.getpid)
        assert raising == [signal.SIGINT]
        started = list(pool._processes.values())
        assert len(started) == 1 and started[0].is_alive()
    finally:
        monkeypatch.undo()
        pool.stop()
