"""``pugu fmt``: print knowledge and problem files in canonical form.

Every file is read and built first, so a file that does not build is reported
with its located error (exit 2) before any file is written. Then the
canonical text (`pugu.lang.printer.format_file`) is printed to stdout, or
written back in place with ``--write``, or compared with the file with
``--check`` (which says how many files are canonical when all are).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import click

from pugu.cli.exits import EXIT_OK, EXIT_PROBLEMS
from pugu.cli.options import emit_json, json_option
from pugu.domains import resolve
from pugu.files import write_atomic
from pugu.inputs import read_input
from pugu.lang.build import build_document
from pugu.lang.printer import format_file
from pugu.lang.reader import ReaderLimits, read_file


@click.command("fmt")
@click.argument("files", nargs=-1, required=True, metavar="FILE...")
@click.option("--write", is_flag=True, help="Rewrite each file in canonical form.")
@click.option(
    "--check", is_flag=True, help="Exit 1 if a file is not in canonical form."
)
@json_option
def fmt_command(files: tuple[str, ...], write: bool, check: bool, as_json: bool) -> int:
    """Print each FILE (a path or a shipped name like rover/navigation) canonically.

    With --write the files are rewritten in place (only those that change);
    with --check nothing is written and the exit code is 1 when some file is
    not canonical. --json prints one object: for each file whether it is
    canonical, whether it was written (--write) or its canonical text.
    """
    if write and check:
        raise click.UsageError("--write and --check cannot be used together")
    formatted = [_format(resolve(name)) for name in files]
    status = EXIT_OK
    report: list[dict[str, object]] = []
    for path, original, text in formatted:
        unchanged = original == text.encode("utf-8")
        entry: dict[str, object] = {
            "file": str(path),
            "sha256": hashlib.sha256(original).hexdigest(),
            "canonical": unchanged,
        }
        if write:
            entry["written"] = not unchanged
        elif not check:
            entry["text"] = text
        report.append(entry)
        if as_json:
            if write and not unchanged:
                write_atomic(path, text)
            status = EXIT_PROBLEMS if check and not unchanged else status
        elif check:
            if not unchanged:
                click.echo(
                    f"{path}: not in canonical form (pugu fmt --write)", err=True
                )
                status = EXIT_PROBLEMS
        elif write:
            if not unchanged:
                write_atomic(path, text)
                click.echo(f"reformatted {path}", err=True)
        else:
            click.echo(text, nl=False)
    if as_json:
        emit_json({"files": report})
    elif check and status == EXIT_OK:
        files_word = "file" if len(formatted) == 1 else "files"
        click.echo(f"{len(formatted)} {files_word} in canonical form", err=True)
    return status


def _format(path: Path) -> tuple[Path, bytes, str]:
    """The file at `path`, its bytes and its canonical text, once it builds.

    The bytes are compared rather than the text, which reading has stripped
    of carriage returns.
    """
    sfile = read_file(path)
    build_document(sfile)
    original = read_input(path, ReaderLimits().max_bytes, "file", "max-file-bytes")
    return path, original, format_file(sfile)
