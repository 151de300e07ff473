"""Loading: problem and knowledge files to a checked, compiled `Problem`.

A problem file names its knowledge files (paths relative to itself); they
load in order, then the problem file's own sections. Every file is read with
the reader's limits, built, checked as a whole (`pugu.kb.check`), and only
then compiled, so a file with errors never reaches an engine. Loading never
executes code a file names: expressions compile from the validated tree.

Limits: files are read under the ``max-file-bytes`` and ``max-depth``
settings given as overrides (the command line's ``--set``), and a scenario
may hold at most ``max-entities`` percepts (docs/reliability.md).
"""

from __future__ import annotations

import hashlib
import os
import stat
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

from pugu.errors import PugDefinitionError, PugResourceError, PugScenarioError
from pugu.inputs import kind_of
from pugu.kb.check import check_documents, sort_diagnostics
from pugu.kb.diagnostics import Diagnostic, Severity
from pugu.kb.knowledge_base import (
    KnowledgeBase,
    belief_pattern,
    compile_knowledge,
    declared_parameters,
)
from pugu.kb.model import BeliefPattern
from pugu.lang.build import Built, Document, build_document, build_recovering
from pugu.lang.reader import ReaderLimits, read_file
from pugu.lang.sexpr import SFile
from pugu.lang.span import Span, quoted, shown
from pugu.lang.syntax import ControlSpec, Percept, ScenarioDef, Value
from pugu.records import record
from pugu.settings import SETTINGS, Settings, apply_settings


@record
class LoadedFile:
    """One file that was read: its path, content hash and built document.

    Read with `recover` (`read_documents`), `built` is what building past
    the bad forms gave (`pugu.lang.build.build_recovering`): the document
    then holds the forms that could be built.
    """

    path: Path
    sha256: str
    document: Document
    built: Built | None = None


@record
class Problem:
    """A scenario ready for the engines: knowledge, percepts, goals, settings."""

    name: str
    kb: KnowledgeBase
    percepts: tuple[Percept, ...]
    controls: tuple[ControlSpec, ...]
    goals: tuple[BeliefPattern, ...]
    settings: Settings
    files: tuple[LoadedFile, ...]
    warnings: tuple[Diagnostic, ...] = ()
    """The checker's warnings for the files (errors stop loading)."""


Reader = Callable[[Path, ReaderLimits | None], SFile]
"""How a file is read: `read_file`, or an editor's texts first (``pugu lsp``)."""


def read_documents(
    path: Path | str,
    limits: ReaderLimits | None = None,
    read: Reader = read_file,
    recover: bool = False,
) -> tuple[LoadedFile, ...]:
    """The knowledge files a file names, in order, then the file itself.

    A knowledge file must be a regular ``.pug`` file once symbolic links
    are resolved (`knowledge_path`), unless the limits allow any file.
    `read` reads each file (the disk's text, unless an editor holds another).
    With `recover`, a form that cannot be built is kept as an error of its
    file (`LoadedFile.built`) instead of raised, and the rest is built.
    """
    limits = limits or ReaderLimits()
    main = _load_file(Path(path), limits, read, recover)
    scenario = main.document.scenario
    files: list[LoadedFile] = []
    seen = {_resolved(main.path)}
    for name, span in scenario.knowledge if scenario else ():
        target = knowledge_path(main.path.parent, name, span, limits.any_knowledge)
        if _resolved(target) in seen:
            continue
        seen.add(_resolved(target))
        files.append(_load_file(target, limits, read, recover))
    return (*files, main)


def knowledge_path(folder: Path, name: str, span: Span, any_file: bool) -> Path:
    """The knowledge file `name` names from a problem file in `folder`.

    The trust rule (docs/reliability.md): relative to the problem file, it
    must resolve (symbolic links followed) to an existing regular file
    whose name ends in ``.pug``; with `any_file` (``--set
    any-knowledge-file=1``) any regular file will do. So a problem file
    from a stranger cannot make pugu read ``/proc/self/environ`` or
    ``/etc/passwd`` and quote it.
    """
    target = folder / name
    named = quoted(name)
    try:
        resolved = Path(os.path.realpath(target))
        mode = os.stat(resolved).st_mode
    except (OSError, ValueError):
        raise PugScenarioError(
            f"knowledge file {named} not found (looked for {shown(str(target))}): "
            "expected a path relative to the problem file",
            span,
        ) from None
    if not stat.S_ISREG(mode):
        raise PugScenarioError(
            f"knowledge file {named} is {kind_of(mode)}: expected a regular file",
            span,
        )
    if not any_file and resolved.suffix != ".pug":
        also = (
            ""
            if resolved.name == Path(name).name
            else f" (it resolves to {quoted(resolved.name)})"
        )
        raise PugScenarioError(
            f"knowledge file {named} is not a .pug file{also}: expected a regular "
            ".pug file (--set any-knowledge-file=1 allows any regular file)",
            span,
        )
    return target


def _resolved(path: Path) -> str:
    return os.path.realpath(path)


def _load_file(
    path: Path, limits: ReaderLimits | None, read: Reader, recover: bool = False
) -> LoadedFile:
    sfile = read(path, limits)
    digest = hashlib.sha256(sfile.span.source.text.encode("utf-8")).hexdigest()
    if not recover:
        return LoadedFile(path, digest, build_document(sfile))
    built = build_recovering(sfile)
    return LoadedFile(path, digest, built.document, built)


UNUSED_CODES = frozenset({"W205", "W206", "W207"})
"""Warnings about unused names: a bad form left out may have used them."""


def check_loaded(files: Sequence[LoadedFile]) -> list[Diagnostic]:
    """Every diagnostic of files read with `recover`, building errors first.

    A form that could not be built is one error (E002) and is left out;
    the rest is checked, without the unused-name warnings the left-out
    form may have made false, unless a concept, function or parameter was
    left out: then nothing is checked (its name would be unknown).
    """
    built = [f.built for f in files if f.built is not None]
    errors = [
        Diagnostic.from_error(e, e.code or "E002") for b in built for e in b.errors
    ]
    documents = files_documents(files)
    if not errors:
        return check_documents(documents)
    found = list(errors)
    if all(b.whole for b in built):
        checked = check_documents(documents)
        found.extend(d for d in checked if d.code not in UNUSED_CODES)
    order = {d.module.file: rank for rank, d in enumerate(documents)}
    return sort_diagnostics(found, order)


def errors_of(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """The diagnostics that are errors, in order."""
    return [d for d in diagnostics if d.severity is Severity.ERROR]


def raise_first_error(diagnostics: Sequence[Diagnostic]) -> None:
    """Raise the first error diagnostic as a `PugDefinitionError`, if any."""
    errors = errors_of(diagnostics)
    if errors:
        first = errors[0]
        more = (
            f" (and {len(errors) - 1} more; run pugu check)" if len(errors) > 1 else ""
        )
        raise PugDefinitionError(first.message + more, first.span, first.code)


def load_problem(
    path: Path | str,
    overrides: Iterable[tuple[str, Value]] = (),
    limits: ReaderLimits | None = None,
) -> Problem:
    """Read, check and compile a problem file with optional setting overrides.

    Without explicit `limits`, the files are read under the reading limits of
    the overrides (``max-file-bytes``, ``max-depth``) or their defaults.
    """
    overrides = list(overrides)
    files = read_documents(path, limits or reader_limits(overrides))
    return problem_of(files, overrides)


def reader_limits(overrides: Iterable[tuple[str, Value]]) -> ReaderLimits:
    """The reader's limits under the setting overrides (other names ignored)."""
    pairs = [(n, v, None) for n, v in overrides if n in SETTINGS]
    return apply_settings(Settings(), pairs).reader_limits()


def problem_of(
    files: Sequence[LoadedFile], overrides: Iterable[tuple[str, Value]] = ()
) -> Problem:
    """Check and compile files already read (knowledge first, problem file last)."""
    diagnostics = check_documents(files_documents(files))
    raise_first_error(diagnostics)
    scenario = files[-1].document.scenario
    if scenario is None:
        raise PugScenarioError(
            f"{files[-1].path} holds no (scenario ...) form: expected a problem file"
        )
    settings = problem_settings(files, scenario, overrides)
    _check_entities(scenario, settings)
    modules = [f.document.module for f in files]
    kb = compile_knowledge(modules, settings.parameters)
    goals = tuple(belief_pattern(g) for g in scenario.goals)
    return Problem(
        scenario.name,
        kb,
        scenario.percepts,
        scenario.controls,
        goals,
        settings,
        tuple(files),
        tuple(d for d in diagnostics if d.severity is Severity.WARNING),
    )


def _check_entities(scenario: ScenarioDef, settings: Settings) -> None:
    if len(scenario.percepts) > settings.max_entities:
        extra = scenario.percepts[settings.max_entities]
        raise PugResourceError(
            f"scenario {scenario.name} has {len(scenario.percepts)} percepts: "
            f"expected at most {settings.max_entities} (setting max-entities)",
            extra.span,
        )


def files_documents(files: Sequence[LoadedFile]) -> list[Document]:
    """The documents of `files`, in load order."""
    return [f.document for f in files]


def problem_settings(
    files: Sequence[LoadedFile],
    scenario: ScenarioDef,
    overrides: Iterable[tuple[str, Value]],
) -> Settings:
    """Defaults, then the knowledge parameters, the file's settings, overrides."""
    modules = [f.document.module for f in files]
    base = Settings(parameters=declared_parameters(modules))
    in_file = [(s.name, s.value, s.span) for s in scenario.settings]
    settings = apply_settings(base, in_file, from_file=True)
    return apply_settings(settings, [(n, v, None) for n, v in overrides])
