"""``pugu check FILE...``: every problem of knowledge and problem files at once.

Each file is read with the knowledge files it names (`pugu.kb.load`), and
the documents are checked together (`pugu.kb.check`). An error that stops a
file from being read or built becomes one diagnostic for that file, and the
other files are still checked. Diagnostics a shared knowledge file draws
for several problem files are printed once.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import click

from pugu.cli.exits import EXIT_BAD_INPUT, EXIT_OK, EXIT_PROBLEMS, EXIT_RESOURCE
from pugu.cli.options import emit_json, json_option
from pugu.cli.signals import arm_cpu_limit
from pugu.cli.written import say_wrote
from pugu.domains import resolve
from pugu.errors import PugError, PugResourceError, PugScenarioError
from pugu.fast.sources import sources
from pugu.files import path_shown, write_atomic
from pugu.kb.check import error_code
from pugu.kb.diagnostics import Diagnostic, Severity
from pugu.kb.knowledge_base import compile_knowledge, declared_parameters
from pugu.kb.load import LoadedFile, check_loaded, read_documents
from pugu.lang.reader import ReaderLimits, read_file
from pugu.settings import Settings


@dataclass(frozen=True, slots=True)
class FileCheck:
    """What checking one command-line file found.

    `files` are the files read (knowledge files first); `exit_code` is the
    code that reading alone calls for (0 when every file could be read);
    `loaded` holds the files as read (none when reading failed).
    """

    files: tuple[str, ...]
    diagnostics: tuple[Diagnostic, ...]
    exit_code: int
    loaded: tuple[LoadedFile, ...] = ()


def check_file(name: str, limits: ReaderLimits | None = None) -> FileCheck:
    """Read the file `name` names (a path or shipped name) and check it."""
    try:
        loaded = read_documents(resolve(name), limits, read_file, True)  # recover
        found = check_loaded(loaded)
    except PugError as problem:
        diagnostic = Diagnostic.from_error(problem, error_code(problem))
        return FileCheck((name,), (diagnostic,), _exit_for(problem))
    except RecursionError:
        # The builder recurses over nested expressions; within the reader's
        # nesting limit this can still exhaust Python's stack.
        diagnostic = Diagnostic(
            Severity.ERROR,
            "E004",
            f"{name}: expressions nested too deeply to build: expected fewer "
            "levels of nesting",
            None,
        )
        return FileCheck((name,), (diagnostic,), EXIT_RESOURCE)
    files = tuple(str(f.path) for f in loaded)
    return FileCheck(files, tuple(found), EXIT_OK, loaded)


def emit_sources(loaded: Sequence[LoadedFile], folder: Path) -> list[Path]:
    """Write the generated sources of checked files' knowledge to ``folder/STEM/``.

    `loaded` are the files as read, the checked file last; each source is
    written atomically.
    """
    modules = [f.document.module for f in loaded]
    kb = compile_knowledge(modules, declared_parameters(modules))
    target = folder / Path(loaded[-1].path).stem
    try:
        target.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise PugScenarioError(
            f"cannot write {path_shown(target)}: {exc.strerror}"
        ) from None
    written = []
    read = [f.path for f in loaded]
    for file_name, text in sources(kb).items():
        write_atomic(target / file_name, text.encode(), inputs=read)
        written.append(target / file_name)
    return written


def _exit_for(problem: PugError) -> int:
    if isinstance(problem, PugResourceError):
        return EXIT_RESOURCE
    if isinstance(problem, PugScenarioError):
        return EXIT_BAD_INPUT
    return EXIT_PROBLEMS


def same_file(name: str) -> str:
    """A key under which every spelling of one file's path is equal."""
    try:
        return str(Path(name).resolve())
    except (OSError, RuntimeError):
        return name


def unique(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """`diagnostics` in order, each distinct finding once.

    A knowledge file that several problem files name (or that is also named
    itself) draws the same findings each time, under one path or another.
    """
    seen: set[tuple[str, str, int, int, str]] = set()
    kept: list[Diagnostic] = []
    for diagnostic in diagnostics:
        span = diagnostic.span
        place = (same_file(span.file), span.line, span.col) if span else ("", 0, 0)
        key = (diagnostic.code, *place, diagnostic.message)
        if key not in seen:
            seen.add(key)
            kept.append(diagnostic)
    return kept


def exit_code(reports: Sequence[FileCheck], *, strict: bool) -> int:
    """The worst outcome: 3 over 2 over 1 (errors, or warnings if `strict`)."""
    code = max((r.exit_code for r in reports), default=EXIT_OK)
    severities = {d.severity for r in reports for d in r.diagnostics}
    if Severity.ERROR in severities or (strict and Severity.WARNING in severities):
        code = max(code, EXIT_PROBLEMS)
    return code


def summary(errors: int, warnings: int, files: int) -> str:
    """The last line of the text output."""
    noun = "file" if files == 1 else "files"
    if not errors and not warnings:
        return f"ok: {files} {noun}, no problems"
    return (
        f"{errors} error{'' if errors == 1 else 's'}, "
        f"{warnings} warning{'' if warnings == 1 else 's'} in {files} {noun}"
    )


@click.command("check")
@click.argument("files", nargs=-1, required=True, metavar="FILE...")
@click.option("--strict", is_flag=True, help="Exit 1 on warnings as well.")
@click.option(
    "--emit",
    "emit_dir",
    type=click.Path(file_okay=False, path_type=Path),
    default=None,
    metavar="DIR",
    help="Also write the Python the fast tier generates for each file's "
    "knowledge into DIR/NAME/ (only when there are no errors).",
)
@json_option
def check_command(
    files: tuple[str, ...], strict: bool, emit_dir: Path | None, as_json: bool
) -> int:
    """Report every error and warning in knowledge and problem files.

    Each FILE is a path or a shipped name such as rover/navigation; a problem
    file is checked together with the knowledge files it names. The summary
    counts every file read.

    Exit codes: 0 no errors (warnings are allowed unless --strict); 1 problems
    found (syntax or definition errors, or warnings with --strict); 2 a file
    is missing or cannot be read; 3 a file is over a resource limit (size or
    nesting).
    """
    arm_cpu_limit(Settings().cpu_limit)  # the default bounds checking too
    reports = [check_file(name) for name in files]
    diagnostics = unique(d for r in reports for d in r.diagnostics)
    errors = sum(d.severity is Severity.ERROR for d in diagnostics)
    warnings = len(diagnostics) - errors
    if emit_dir is not None and not errors:
        for report in reports:
            written = emit_sources(report.loaded, emit_dir)
            if written:  # wrote emitted/rover/ (generated code, 3 files)
                say_wrote(
                    f"{written[0].parent}/", f"generated code, {len(written)} files"
                )
    if as_json:
        emit_json(
            {
                "diagnostics": [d.to_json() for d in diagnostics],
                "errors": errors,
                "warnings": warnings,
            }
        )
    else:
        for diagnostic in diagnostics:
            click.echo(diagnostic.render())
        read = {same_file(f) for r in reports for f in r.files}
        click.echo(summary(errors, warnings, len(read)))
    return exit_code(reports, strict=strict)
