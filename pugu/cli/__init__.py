"""The ``pugu`` command line: one click group, one module per command.

`main` runs a command and returns its exit code. Every `PugError` is printed
as its located message, never as a traceback (``--debug`` shows one).
Exit codes: 0 clean or solved; 1 problems found, no plan, a partial plan or a
failed run (an internal error counts as a failed run); 2 bad input or usage;
3 a resource limit reached; 130 interrupted.
"""

from __future__ import annotations

import sys
import traceback

import click

from pugu.errors import PugError

EXIT_OK = 0
EXIT_PROBLEMS = 1
EXIT_BAD_INPUT = 2
EXIT_RESOURCE = 3
EXIT_INTERRUPTED = 130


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


def main(argv: list[str] | None = None) -> int:
    """Run the command line with `argv` and return the exit code."""
    args = sys.argv[1:] if argv is None else argv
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
    except (KeyboardInterrupt, click.Abort):
        click.echo("interrupted", err=True)
        return EXIT_INTERRUPTED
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


_register()
