"""Signals before and after a command runs: exit at once, without a traceback.

The entry point (`pugu.__main__`, which the ``pugu`` console script and
``python -m pugu`` run) calls `guard_start_up` on its first line, before
anything else is imported; `pugu.cli` does too, for a console script made
when the entry point was ``pugu.cli:main``. When this process is the
``pugu`` command (not a program or a test that imports `pugu.cli`, nor a
sweep's worker), SIGINT and SIGTERM from then on print ``pugu: interrupted
by SIGINT; the run was stopped`` and end the process with 130 or 143
(`os._exit`, so nothing half-imported can print a traceback). While the
command itself runs, `pugu.cli.signals.stop_signals` replaces these
handlers with ones that unwind the run (closing its trace) and puts them
back when it ends, so a signal while the interpreter exits is handled here
too. The last thing the interpreter runs before it tears itself down (the
first exit handler registered, `finish_quietly`) ignores both signals from
then on: the command has ended and said all it had to, and Python would
otherwise put the default handlers back and let a late signal kill the
process without a word.

This module imports nothing but the standard library's `atexit`,
`contextlib`, `os`, `signal` and `sys`, so the guard is in place about a
millisecond after the entry point starts.
"""

from __future__ import annotations

import atexit
import contextlib
import os
import signal
import sys
from collections.abc import Callable, Iterator
from types import FrameType

COMMAND_SCRIPTS = frozenset({"pugu", "pugu.exe", "pugu-script.py"})
"""Names of the console script that runs the command line."""


def guard_start_up() -> bool:
    """Install the start-up handlers if this process is the ``pugu`` command.

    Returns whether they were installed.
    """
    if not is_command():
        return False
    try:
        for number in (signal.SIGINT, signal.SIGTERM):
            signal.signal(number, exit_now)
    except ValueError:  # not the main thread: leave the process's handlers
        return False
    atexit.register(finish_quietly)  # the first registered runs last
    return True


def finish_quietly() -> None:
    """Ignore SIGINT and SIGTERM while the interpreter tears itself down.

    Python puts the default handlers back as it ends, after the exit
    handlers have run; a signal then would kill the process the default way.
    Ignored, it leaves the exit code the command ended with.
    """
    with contextlib.suppress(ValueError):  # not the main thread
        for number in (signal.SIGINT, signal.SIGTERM):
            signal.signal(number, signal.SIG_IGN)


def is_command() -> bool:
    """Whether the running program is pugu's command line itself."""
    if _worker():
        return False
    main = sys.modules.get("__main__")
    spec = getattr(main, "__spec__", None)
    if getattr(spec, "name", None) == "pugu.__main__":  # python -m pugu
        return True
    script = getattr(main, "__file__", None)
    return isinstance(script, str) and os.path.basename(script) in COMMAND_SCRIPTS


def _worker() -> bool:
    """Whether this process is a multiprocessing child (a sweep's worker)."""
    multiprocessing = sys.modules.get("multiprocessing")
    if multiprocessing is None:
        return False
    return multiprocessing.parent_process() is not None


def stopped_message(signum: int | None) -> str:
    """The line (no newline) a run stopped by signal `signum` ends with.

    ``pugu: interrupted by SIGINT; the run was stopped``; without a signal
    number (a `KeyboardInterrupt` raised by other code), ``pugu:
    interrupted; the run was stopped``.
    """
    by = "" if signum is None else f" by {signal.Signals(signum).name}"
    return f"pugu: interrupted{by}; the run was stopped"


def stop_exit_code(signum: int) -> int:
    """The exit code of a run stopped by signal `signum`: the shell's 128 + it."""
    return 128 + signum


def exit_now(signum: int, frame: FrameType | None) -> None:
    """Say that the run was stopped, and end the process with 128 + `signum`."""
    del frame
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.SIG_IGN)
    message = f"{stopped_message(signum)}\n"
    with contextlib.suppress(OSError):  # no standard error: the code says it
        os.write(2, message.encode())
    os._exit(stop_exit_code(signum))


Handler = Callable[[int, FrameType | None], object] | int | None


@contextlib.contextmanager
def signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM while the block runs; then deliver the first held.

    For a moment a stop must not cut in two: starting a worker process,
    whose new interpreter reads its start-up data from a pipe its parent
    writes (a parent stopped in between leaves the child printing the
    traceback of a broken read). Once the block is done, the handlers the
    process had are back, and a signal that came meanwhile is raised again
    for them. Outside the main thread nothing is held.
    """
    held: list[int] = []

    def hold(signum: int, frame: FrameType | None) -> None:
        del frame
        if not held:
            held.append(signum)

    numbers = (signal.SIGINT, signal.SIGTERM)
    try:
        previous: dict[int, Handler] = {n: signal.signal(n, hold) for n in numbers}
    except ValueError:  # not the main thread: signals cannot be held here
        yield
        return
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, signal.SIG_DFL if handler is None else handler)
        if held:
            signal.raise_signal(held[0])
