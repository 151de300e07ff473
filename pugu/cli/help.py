"""``pugu help [COMMAND [SUBCOMMAND]]``: a command's ``--help``, by name.

``pugu help plan`` prints what ``pugu plan --help`` prints, ``pugu help
sweep report`` what ``pugu sweep report --help`` does, and ``pugu help``
alone the list of commands. A name that is not a command is a usage error
(exit 2), found as the command line itself finds commands.
"""

from __future__ import annotations

import click


@click.command("help")
@click.argument("names", nargs=-1, metavar="[COMMAND [SUBCOMMAND]]")
@click.pass_context
def help_command(ctx: click.Context, names: tuple[str, ...]) -> int:
    """Show the help of COMMAND, as COMMAND --help does; alone, list the commands.

    Exit 0; 2 when COMMAND is not a command.
    """
    current = ctx.find_root()
    for name in names:
        group = current.command
        if not isinstance(group, click.Group):
            raise click.UsageError(
                f"{current.command_path} has no subcommands: expected "
                f"pugu help {' '.join(names[: names.index(name)])}"
            )
        _, command, _ = group.resolve_command(current, [name])
        assert command is not None  # resolve_command fails otherwise
        current = click.Context(command, info_name=name, parent=current)
    click.echo(current.get_help())
    return 0
