"""``pugu fmt``: print knowledge and problem files in canonical form.

Every file is read and built first, so a file that does not build is reported
with its located error (exit 2) before any file is written. Then the
canonical text (`pugu.lang.printer.format_file`) is printed to stdout, or
written back in place with ``--write``, or compared with the file with
``--check``.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

import click

from pugu.cli import EXIT_OK, EXIT_PROBLEMS
from pugu.domains import resolve
from pugu.errors import PugScenarioError
from pugu.lang.build import build_document
from pugu.lang.printer import format_file
from pugu.lang.reader import read_file


@click.command("fmt")
@click.argument("files", nargs=-1, required=True, metavar="FILE...")
@click.option("--write", is_flag=True, help="Rewrite each file in canonical form.")
@click.option(
    "--check", is_flag=True, help="Exit 1 if a file is not in canonical form."
)
def fmt_command(files: tuple[str, ...], write: bool, check: bool) -> int:
    """Print each FILE (a path or a shipped name like rover/navigation) canonically.

    With --write the files are rewritten in place (only those that change);
    with --check nothing is written and the exit code is 1 when some file is
    not canonical.
    """
    if write and check:
        raise click.UsageError("--write and --check cannot be used together")
    formatted = [_format(resolve(name)) for name in files]
    status = EXIT_OK
    for path, original, text in formatted:
        unchanged = original == text.encode("utf-8")
        if check:
            if not unchanged:
                click.echo(
                    f"{path}: not in canonical form (pugu fmt --write)", err=True
                )
                status = EXIT_PROBLEMS
        elif write:
            if not unchanged:
                write_atomically(path, text)
                click.echo(f"reformatted {path}", err=True)
        else:
            click.echo(text, nl=False)
    return status


def _format(path: Path) -> tuple[Path, bytes, str]:
    """The file at `path`, its bytes and its canonical text, once it builds.

    The bytes are compared rather than the text, which reading has stripped
    of carriage returns.
    """
    sfile = read_file(path)
    build_document(sfile)
    try:
        original = path.read_bytes()
    except OSError as exc:
        raise PugScenarioError(f"cannot read {path}: {exc.strerror}") from None
    return path, original, format_file(sfile)


def write_atomically(path: Path, text: str) -> None:
    """Replace the file at `path` by `text`, keeping its mode.

    The text goes to a temporary file in the same directory, which then
    replaces the original in one `os.replace`, so a reader never sees half a
    file. A symbolic link is followed and its target rewritten.

    Raises:
        PugScenarioError: the file or its directory cannot be written.
    """
    target = Path(os.path.realpath(path))
    try:
        mode = stat.S_IMODE(target.stat().st_mode)
        handle, temp = tempfile.mkstemp(
            dir=target.parent, prefix=f".{target.name}.", suffix=".tmp"
        )
    except OSError as exc:
        raise PugScenarioError(f"cannot write {path}: {exc.strerror}") from None
    try:
        with os.fdopen(handle, "wb") as stream:
            stream.write(text.encode("utf-8"))
            stream.flush()
            os.fsync(stream.fileno())
        os.chmod(temp, mode)
        os.replace(temp, target)
    except OSError as exc:
        Path(temp).unlink(missing_ok=True)
        raise PugScenarioError(f"cannot write {path}: {exc.strerror}") from None
