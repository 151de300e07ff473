"""The local executor: a process pool whose workers die with the sweep.

`LocalPool` is a standard `ProcessPoolExecutor` with three choices made.
Workers are *spawned* (a fresh interpreter that imports pugu, as a Dask
worker is, never a fork of a parent that holds threads and a database
connection). Each worker exits when the sweep that started it is gone: a
pool worker would otherwise outlive a sweep killed with SIGKILL, waiting
forever on its task queue (it holds both ends of the queue's pipe, so it
never sees the end of it). And workers ignore SIGINT: on Ctrl-C the sweep
process alone stops, and `LocalPool.stop` ends the cells in flight, instead of
every worker printing its own KeyboardInterrupt.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from collections.abc import Callable
from concurrent.futures import InvalidStateError, ProcessPoolExecutor
from types import TracebackType

from pugu.start import signals_deferred

POOL_SOURCE = os.path.join("concurrent", "futures", "process.py")
"""Where the pool's manager thread runs (`quiet_cancelled`)."""

PARENT_POLL = 0.25
"""Seconds between a worker's checks that its sweep is still alive."""


class LocalPool(ProcessPoolExecutor):
    """A pool of `workers` spawned processes that exit with this one."""

    def __init__(self, workers: int) -> None:
        # the workers start later, on demand: every child not already here
        # when the pool is made is one of them
        self._earlier = {p.pid for p in multiprocessing.active_children()}
        super().__init__(
            workers,
            mp_context=multiprocessing.get_context("spawn"),
            initializer=start_worker,
            initargs=(os.getpid(),),
        )

    def _spawn_process(self) -> None:
        """Start one worker, with no stop in the middle (`signals_deferred`).

        A SIGINT or SIGTERM while the new interpreter waits for the data its
        parent writes to it would end the sweep before the worker is listed,
        leaving it to print a traceback of its broken read; held until the
        worker is started and listed, the stop then ends it with the others.
        """
        with signals_deferred():
            super()._spawn_process()  # type: ignore[misc]

    def stop(self) -> None:
        """Cancel the queued cells and end the workers, abandoning cells in flight.

        Python 3.11's pool manager thread then tries to fail the cancelled
        cells and dies with `InvalidStateError` (later versions ignore it);
        that error is not printed (`quiet_cancelled`).
        """
        threading.excepthook = quiet_cancelled(threading.excepthook)
        self.shutdown(wait=False, cancel_futures=True)
        for child in multiprocessing.active_children():
            if child.pid not in self._earlier:
                child.terminate()


def quiet_cancelled(
    previous: Callable[[threading.ExceptHookArgs], object],
) -> Callable[[threading.ExceptHookArgs], object]:
    """A thread exception hook that drops a stopped pool's `InvalidStateError`.

    Only that error, raised in `concurrent.futures.process` (the manager
    thread marking a cancelled cell as failed), is dropped; every other
    exception goes to `previous`.
    """

    def hook(args: threading.ExceptHookArgs) -> object:
        if args.exc_type is InvalidStateError and _raised_in_pool(args.exc_traceback):
            return None
        return previous(args)

    return hook


def _raised_in_pool(trace: TracebackType | None) -> bool:
    while trace is not None:
        if trace.tb_frame.f_code.co_filename.endswith(POOL_SOURCE):
            return True
        trace = trace.tb_next
    return False


def start_worker(parent: int) -> None:
    """In a new worker: ignore SIGINT, and exit when `parent` is gone.

    A daemon thread polls the parent process id; when the parent dies the
    worker is re-parented, and it exits at once, abandoning any cell in
    flight (its result would have nowhere to go).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_POLL)
        os._exit(1)

    threading.Thread(target=watch, name="pugu-parent-watch", daemon=True).start()
