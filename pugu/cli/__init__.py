"""The ``pugu`` command line: one click group, one module per command.

`main` runs a command and returns its exit code. Every `PugError` is printed
as its located message, never as a traceback (``--debug`` shows one).
Exit codes: 0 clean or solved; 1 problems found, no plan, a partial plan or a
failed run (an internal error counts as a failed run); 2 bad input or usage;
3 a resource limit reached; 130 interrupted (SIGINT, Ctrl-C); 143 terminated
(SIGTERM).

While a command runs, `main` turns SIGINT and SIGTERM into `PugInterrupted`
and keeps a CPU-time safety net (`pugu.cli.signals`); the exit codes are in
`pugu.cli.exits`. The command modules import those two, never this package;
`pugu.cli.commands` imports each of them only when its command runs, so
starting the command line loads no engine.
docs/reliability.md has the whole policy.
"""

from __future__ import annotations

# ruff: noqa: E402 (the imports follow the start-up guard on purpose)
from pugu.start import guard_start_up, stopped_message

guard_start_up()  # first: before click and the engines are imported (issue 23)

import contextlib
import sys

import click

from pugu import __version__
from pugu.cli.commands import LazyCommands
from pugu.cli.exits import (
    EXIT_BAD_INPUT,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_PROBLEMS,
    EXIT_RESOURCE,
)
from pugu.cli.output import exited_for, flushed, is_output_error, report
from pugu.cli.signals import CPU_GRACE, CpuLimitExpired, stop_signals
from pugu.errors import PugError, PugInterrupted, PugResourceError


@click.group(cls=LazyCommands, context_settings={"help_option_names": ["-h", "--help"]})
@click.option("--debug", is_flag=True, help="Show Python tracebacks on errors.")
@click.version_option(version=__version__, prog_name="pugu")
@click.pass_context
def cli(ctx: click.Context, debug: bool) -> None:
    """pugu: the PUG/U cognitive architecture for embodied agents."""
    ctx.ensure_object(dict)["debug"] = debug


def main(argv: list[str] | None = None) -> int:
    """Run the command line with `argv` and return the exit code."""
    args = sys.argv[1:] if argv is None else argv
    _escaping_output()
    try:
        with stop_signals():
            try:
                code = _run(args)
            except CpuLimitExpired as expired:  # the timer, as the command ended
                code = _over_time(expired)
            return flushed(code)  # a full disk or closed pipe shows here, too
    except PugInterrupted as stop:  # a signal between the command and its end
        click.echo(stopped_message(stop.signum), err=True)
        return stop.exit_code


def _escaping_output() -> None:
    r"""Print what standard output cannot encode as escapes, not as a crash.

    A name read from a trace or a file system may hold a lone surrogate
    (an undecodable byte of a file name, or ``\ud800`` in JSON); it prints
    as ``\udcff``. Streams that cannot be reconfigured (a test's) stay.
    """
    reconfigure = getattr(sys.stdout, "reconfigure", None)
    if reconfigure is not None:
        with contextlib.suppress(ValueError, OSError):
            reconfigure(errors="backslashreplace")


def _run(args: list[str]) -> int:
    """The command's exit code, every failure turned into a message."""
    debug = "--debug" in args
    state: dict[str, object] = {}  # the commands' shared object (ctx.obj)
    try:
        result = cli.main(args=args, prog_name="pugu", standalone_mode=False, obj=state)
    except PugError as error:
        if debug:
            _print_traceback()
        click.echo(error.render(), err=True)
        if wants_json(args, state):
            from pugu.cli.failure import error_json  # here: only a failure asks

            error_json(error)
        return error.exit_code
    except click.exceptions.Exit as done:
        return int(done.exit_code)
    except click.ClickException as error:
        error.show()
        if wants_json(args, state):
            from pugu.cli.failure import usage_json  # here: only a failure asks

            usage_json(error)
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
    except SystemExit as done:  # click's or rich's own exit on a closed pipe
        found = exited_for(done)
        if found is None:
            raise
        return report(found)
    except OSError as error:
        return _os_error(error, debug)
    except Exception as error:  # a bug in pugu: say so, without a traceback
        wrapped = _wrapped_interrupt(error)
        if wrapped is not None:
            return _interrupted(wrapped)
        return _internal(error, debug)
    return int(result) if isinstance(result, int) else EXIT_OK


def _wrapped_interrupt(error: BaseException) -> PugInterrupted | None:
    """The signal's `PugInterrupted` that `error` wraps, if it wraps one.

    Python 3.11 wraps an exception raised while a class is being made (a
    signal arriving as a module imported late defines its records) in a
    `RuntimeError` ("Error calling __set_name__"); that is a stop, not a bug.
    """
    seen: set[int] = set()
    cause: BaseException | None = error
    while cause is not None and id(cause) not in seen:
        if isinstance(cause, PugInterrupted):
            return cause
        seen.add(id(cause))
        cause = cause.__cause__ or cause.__context__
    return None


def wants_json(args: list[str], state: dict[str, object]) -> bool:
    """Whether a failed command prints its error as JSON (`pugu.cli.failure`).

    The command line asks for JSON (``--json``, before any ``--``) and the
    command printed no JSON object yet (`state`, the commands' shared
    object, where `pugu.cli.options.emit_json` notes one), so standard
    output holds one object either way.
    """
    if state.get("json_emitted"):  # pugu.cli.options.EMITTED
        return False
    return "--json" in (args[: args.index("--")] if "--" in args else args)


def _os_error(error: OSError, debug: bool) -> int:
    """An operating-system error: bad input on a path, failed output, or a bug.

    An error on a named path (too long, missing, not a folder, no
    permission) is bad input, named with its reason (exit 2); one that
    standard output fails with is `pugu.cli.output`'s; anything else is a
    bug in pugu.
    """
    if error.filename is not None:
        from pugu.files import path_error  # here: tempfile is slow to import

        if debug:
            _print_traceback()
        click.echo(path_error(error.filename, error, "use").render(), err=True)
        return EXIT_BAD_INPUT
    if is_output_error(error):
        return report(error)
    return _internal(error, debug)


def _internal(error: Exception, debug: bool) -> int:
    """A bug in pugu: say so, without a traceback (``--debug`` shows it)."""
    if debug:
        _print_traceback()
    click.echo(
        f"internal error: {type(error).__name__}: {error} (this is a bug in "
        "pugu; run with --debug for the traceback and please report it)",
        err=True,
    )
    return EXIT_PROBLEMS


def _print_traceback() -> None:
    """The traceback of the error being handled (``--debug``)."""
    import traceback  # here: only --debug prints one (start-up, issue 17)

    traceback.print_exc()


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
        click.echo(stopped_message(cause.signum), err=True)
        return cause.exit_code
    click.echo(stopped_message(None), err=True)
    return EXIT_INTERRUPTED
