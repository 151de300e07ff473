"""The ``pugu`` command line: one click group, one module per command.

`main` runs a command and returns its exit code. Every `PugError` is printed
as its located message, never as a traceback (``--debug`` shows one).
Exit codes: 0 clean or solved; 1 problems found, no plan, a partial plan or a
failed run (an internal error counts as a failed run); 2 bad input or usage;
3 a resource limit reached; 130 interrupted (SIGINT, Ctrl-C); 143 terminated
(SIGTERM).

While a command runs, `main` turns SIGINT and SIGTERM into `PugInterrupted`,
which unwinds the run like any exception, so an open trace is closed with its
``run_finished`` event; a second signal while the run unwinds is ignored. A
command that knows its ``cpu-limit`` calls `arm_cpu_limit`, and a run still
going one CPU second past the limit is stopped with a resource error (exit
3): a safety net for engines that only check the limit between steps.
docs/reliability.md has the whole policy.
"""

from __future__ import annotations

import contextlib
import signal
import sys
import traceback
from collections.abc import Callable, Iterator
from types import FrameType
from typing import Any

import click

from pugu.errors import PugError, PugInterrupted, PugResourceError

EXIT_OK = 0
EXIT_PROBLEMS = 1
EXIT_BAD_INPUT = 2
EXIT_RESOURCE = 3
EXIT_INTERRUPTED = 130
EXIT_TERMINATED = 143

CPU_GRACE = 1.0
"""CPU seconds past ``cpu-limit`` before the safety net stops a run."""

_STOP_SIGNALS = {"SIGINT": signal.SIGINT, "SIGTERM": signal.SIGTERM}


class CpuLimitExpired(BaseException):
    """Raised by the CPU-time safety net when a run overruns ``cpu-limit``.

    A BaseException, so that code catching ``Exception`` (an evaluator
    explaining a failure) cannot swallow it.
    """

    def __init__(self, seconds: float) -> None:
        super().__init__(f"CPU-time limit of {seconds:g} s reached")
        self.seconds = seconds


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--debug", is_flag=True, help="Show Python tracebacks on errors.")
@click.version_option(package_name="pugu")
@click.pass_context
def cli(ctx: click.Context, debug: bool) -> None:
    """pugu: the PUG/U cognitive architecture for embodied agents."""
    ctx.obj = {"debug": debug}


def _register() -> None:
    from pugu.cli import commands

    for command in commands.COMMANDS:
        cli.add_command(command)


_Handler = Callable[[int, FrameType | None], Any] | int | None
"""What `signal.getsignal` returns."""


class _CpuTimer:
    """The SIGPROF handler of one command's CPU limit, and the one it replaced."""

    def __init__(self, seconds: float, previous: _Handler) -> None:
        self.seconds = seconds
        self.previous = previous

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        del signum, frame
        raise CpuLimitExpired(self.seconds)


def arm_cpu_limit(seconds: float) -> None:
    """Stop the current run when it has used `seconds` (+ `CPU_GRACE`) more CPU.

    Only inside `main` (which disarms the timer when the command ends) and
    where interval timers exist; elsewhere nothing happens, so the library
    and a profiler's own SIGPROF timer are left alone.
    """
    if not hasattr(signal, "setitimer") or signal.getsignal(signal.SIGINT) is not _stop:
        return
    previous = signal.getsignal(signal.SIGPROF)
    if isinstance(previous, _CpuTimer):
        previous = previous.previous
    signal.signal(signal.SIGPROF, _CpuTimer(seconds, previous))
    signal.setitimer(signal.ITIMER_PROF, seconds + CPU_GRACE)


def _disarm() -> None:
    """Stop the CPU timer `arm_cpu_limit` set, if any, and restore SIGPROF."""
    timer = signal.getsignal(signal.SIGPROF) if hasattr(signal, "setitimer") else None
    if isinstance(timer, _CpuTimer):
        signal.setitimer(signal.ITIMER_PROF, 0)
        previous = signal.SIG_DFL if timer.previous is None else timer.previous
        signal.signal(signal.SIGPROF, previous)


def _stop(signum: int, frame: FrameType | None) -> None:
    """The first SIGINT or SIGTERM: ignore the next ones and unwind the run."""
    del frame
    for number in _STOP_SIGNALS.values():
        signal.signal(number, signal.SIG_IGN)
    name = signal.Signals(signum).name
    raise PugInterrupted(signum, name)


@contextlib.contextmanager
def _signals() -> Iterator[None]:
    """SIGINT and SIGTERM handlers (and the CPU timer), for one command.

    Only the main thread may set handlers; elsewhere (main called from a
    thread) the process keeps its own. The previous handlers come back after.
    """
    try:
        saved = {n: signal.signal(n, _stop) for n in _STOP_SIGNALS.values()}
    except ValueError:
        yield
        return
    try:
        yield
    finally:
        _disarm()
        stopped = signal.getsignal(signal.SIGINT) is signal.SIG_IGN
        for number, handler in saved.items():
            # After a stop, further signals stay ignored until the process
            # exits, so a second Ctrl-C cannot kill it on the way out.
            signal.signal(number, signal.SIG_IGN if stopped else handler)


def main(argv: list[str] | None = None) -> int:
    """Run the command line with `argv` and return the exit code."""
    args = sys.argv[1:] if argv is None else argv
    try:
        with _signals():
            return _run(args)
    except PugInterrupted as stop:  # a signal between the command and its end
        click.echo(f"pugu: {stop}", err=True)
        return stop.exit_code
    except CpuLimitExpired as expired:  # the timer, just as the command ended
        return _over_time(expired)


def _run(args: list[str]) -> int:
    """The command's exit code, every failure turned into a message."""
    debug = "--debug" in args
    try:
        result = cli.main(args=args, prog_name="pugu", standalone_mode=False)
    except PugError as error:
        if debug:
            traceback.print_exc()
        click.echo(error.render(), err=True)
        return error.exit_code
    except click.exceptions.Exit as done:
        return int(done.exit_code)
    except click.ClickException as error:
        error.show()
        return EXIT_BAD_INPUT
    except RecursionError:
        click.echo(
            "error: input nested too deeply to process (resource limit)", err=True
        )
        return EXIT_RESOURCE
    except CpuLimitExpired as expired:
        return _over_time(expired)
    except (KeyboardInterrupt, click.Abort) as stop:
        return _interrupted(stop)
    except Exception as error:  # a bug in pugu: say so, without a traceback
        if debug:
            traceback.print_exc()
        click.echo(
            f"internal error: {type(error).__name__}: {error} (this is a bug in "
            "pugu; run with --debug for the traceback and please report it)",
            err=True,
        )
        return EXIT_PROBLEMS
    return int(result) if isinstance(result, int) else EXIT_OK


def _over_time(expired: CpuLimitExpired) -> int:
    message = (
        f"{expired} (setting cpu-limit): the run was stopped {CPU_GRACE:g} s "
        "past the limit"
    )
    click.echo(PugResourceError(message).render(), err=True)
    return EXIT_RESOURCE


def _interrupted(stop: BaseException) -> int:
    """Say that the run was stopped, and by what; the exit code for it.

    click turns a KeyboardInterrupt raised in a command into `click.Abort`,
    keeping the interrupt as its cause.
    """
    cause = stop.__cause__ if isinstance(stop, click.Abort) else stop
    if isinstance(cause, PugInterrupted):
        click.echo(f"pugu: {cause}; the run was stopped", err=True)
        return cause.exit_code
    click.echo("pugu: interrupted; the run was stopped", err=True)
    return EXIT_INTERRUPTED


_register()
