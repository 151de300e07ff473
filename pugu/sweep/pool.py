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
from concurrent.futures import ProcessPoolExecutor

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

    def stop(self) -> None:
        """Cancel the queued cells and end the workers, abandoning cells in flight."""
        self.shutdown(wait=False, cancel_futures=True)
        for child in multiprocessing.active_children():
            if child.pid not in self._earlier:
                child.terminate()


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
