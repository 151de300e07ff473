"""Diagnostics as the editor's text stands: what ``pugu check`` would say.

`diagnose` reads a file with the knowledge files it names, as ``pugu check
FILE`` does (`pugu.kb.load.read_documents`, then `pugu.kb.load.check_loaded`,
going on past a form that cannot be built), but from the texts the editor
holds, so the codes, messages and places are those of ``pugu check --json``
on the same text. `placed` sorts them into those in
the file itself and the errors found in the files it names, which the
editor is shown at the ``:knowledge`` entry that names the file.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from pugu.errors import PugError
from pugu.kb.check import error_code
from pugu.kb.diagnostics import Diagnostic, Severity
from pugu.kb.load import check_loaded, read_documents
from pugu.lang.sexpr import AtomKind, SFile, SList
from pugu.lang.span import Span
from pugu.lsp.sources import Sources, key, knowledge_names


def diagnose(path: Path, sources: Sources) -> list[Diagnostic]:
    """Every diagnostic ``pugu check PATH`` gives for the editor's texts."""
    try:
        loaded = read_documents(path, None, sources.read, recover=True)
        return check_loaded(loaded)
    except PugError as problem:
        return [Diagnostic.from_error(problem, error_code(problem))]
    except RecursionError:
        return [
            Diagnostic(
                Severity.ERROR,
                "E004",
                f"{path}: expressions nested too deeply to build: expected fewer "
                "levels of nesting",
                None,
            )
        ]


def placed(
    path: Path, diagnostics: Sequence[Diagnostic], sfile: SFile | None
) -> list[tuple[Diagnostic, Span | None]]:
    """The diagnostics to show in the file at `path`, each with where to show it.

    A diagnostic in the file is shown at its own span; an error in a file it
    names at the ``:knowledge`` string naming that file (its span, or None
    when the file does not read); a warning in another file belongs to that
    file and is left out; a diagnostic without a span is shown at None.
    """
    here = key(path)
    entries = _knowledge_entries(path, sfile)
    shown: list[tuple[Diagnostic, Span | None]] = []
    for diagnostic in diagnostics:
        span = diagnostic.span
        if span is None:
            shown.append((diagnostic, None))
        elif key(Path(span.file)) == here:
            shown.append((diagnostic, span))
        elif diagnostic.severity is Severity.ERROR:
            shown.append((diagnostic, entries.get(key(Path(span.file)))))
    return shown


def _knowledge_entries(path: Path, sfile: SFile | None) -> dict[Path, Span]:
    """The span of each ``:knowledge`` string, by the file it names."""
    if sfile is None:
        return {}
    names = set(knowledge_names(sfile))
    found: dict[Path, Span] = {}
    stack: list[SList] = [f for f in sfile.forms if isinstance(f, SList)]
    while stack:
        for item in stack.pop().items:
            if isinstance(item, SList):
                stack.append(item)
            elif item.kind is AtomKind.STRING and item.name in names:
                found.setdefault(key(path.parent / item.name), item.span)
    return found


def elsewhere(diagnostic: Diagnostic, path: Path) -> bool:
    """Whether `diagnostic` is about another file than the one at `path`."""
    span = diagnostic.span
    return span is not None and key(Path(span.file)) != key(path)
