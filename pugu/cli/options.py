"""Options and output shared by the commands: ``--set``, ``--json``, loading.

Every ``--json`` object carries ``schema_version`` and ``pugu_version``, and,
for a command that ran on a problem, the problem's ``inputs`` (files with
their content hashes) and ``settings`` (`emit_json`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import fields
from typing import Any, TypeVar

import click

from pugu import __version__
from pugu.cli.signals import arm_cpu_limit
from pugu.domains import resolve
from pugu.kb.load import Problem, load_problem
from pugu.settings import (
    SAMPLING_SETTINGS,
    Settings,
    apply_settings,
    parse_assignment,
)

F = TypeVar("F", bound=Callable[..., Any])

SCHEMA_VERSION = 3
"""The version of every ``--json`` object and of the trace schema.

Version 2 added what holds at each plan's end (``goals_held``,
``goals_unmet``, ``goals_undone``, ``negative_states``) to ``pugu plan --json``
and to the trace's ``ranking`` event, and the forward-chaining fallback's
``task_node`` role and status ``forward``. Version 3 added sampled planning
(the ``samples`` event, ``samples`` in ``ranking`` and in ``pugu plan
--json``), ``violations``, ``clean`` and ``world`` in ``pugu run`` and
``pugu evaluate --json`` (and a failed run's ``ending``), ``why`` in
``pugu plan`` and ``pugu simulate --json``, each negative event's ``ids``
and ``value`` and the grouped
``negative_sources`` in ``pugu simulate --json``, and the ``error`` object
of a failing command's ``--json``. Everything of earlier versions is kept.
"""


EMITTED = "json_emitted"
"""The key of the commands' shared object (``ctx.obj``) that `emit_json` sets."""


def set_option(function: F) -> F:
    """``--set NAME=VALUE``, repeatable: override a setting or parameter."""
    return click.option(
        "--set",
        "sets",
        multiple=True,
        metavar="NAME=VALUE",
        help="Override a setting or a knowledge parameter (repeatable).",
    )(function)


def json_option(function: F) -> F:
    """``--json``: print one JSON object on stdout instead of text."""
    return click.option(
        "--json", "as_json", is_flag=True, help="Print one JSON object on stdout."
    )(function)


def quiet_option(function: F) -> F:
    """``--quiet``: do not show the checker's warnings for the files loaded."""
    return click.option(
        "--quiet",
        is_flag=True,
        help="Do not show the checker's warnings for the files loaded.",
    )(function)


def load(scenario: str, sets: Sequence[str], quiet: bool = True) -> Problem:
    """The problem a command-line argument names, with ``--set`` applied.

    Unless `quiet`, the checker's warnings for the files loaded are shown
    on standard error first (``pugu check`` shows them too).
    """
    overrides = [parse_assignment(text) for text in sets]
    # Loading (reading, checking, compiling) runs under the command line's
    # cpu-limit (or the default) too, before the file's own can be known.
    arm_cpu_limit(loading_cpu_limit(overrides))
    problem = load_problem(resolve(scenario), overrides)
    arm_cpu_limit(problem.settings.cpu_limit)
    if not quiet:
        for warning in problem.warnings:
            click.echo(warning.render(), err=True)
    return problem


def loading_cpu_limit(overrides: Sequence[tuple[str, str]]) -> float:
    """The ``cpu-limit`` that bounds loading: ``--set``'s, else the default."""
    pairs = [(n, v, None) for n, v in overrides if n == "cpu-limit"]
    return apply_settings(Settings(), pairs).cpu_limit


def inputs(problem: Problem) -> list[dict[str, str]]:
    """The files a problem was read from, with their content hashes."""
    return [{"file": f.path.name, "sha256": f.sha256} for f in problem.files]


def settings_json(problem: Problem) -> dict[str, Any]:
    """The settings in force, parameters included, as JSON values."""
    settings = problem.settings
    values: dict[str, Any] = {
        f.name: getattr(settings, f.name)
        for f in fields(settings)
        if settings.plan_samples or f.name not in SAMPLING_SETTINGS
    }
    values["parameters"] = dict(sorted(settings.parameters.items()))
    return values


def emit_json(payload: dict[str, Any], problem: Problem | None = None) -> None:
    """Print `payload` as JSON: sorted keys, no NaN, with a schema version.

    With `problem`, the object also carries its ``inputs`` and ``settings``.
    """
    body: dict[str, Any] = {"schema_version": SCHEMA_VERSION}
    body["pugu_version"] = __version__
    if problem is not None:
        body["inputs"] = inputs(problem)
        body["settings"] = settings_json(problem)
    body.update(payload)
    import json  # here: only --json prints JSON (start-up, issue 17)

    click.echo(json.dumps(body, sort_keys=True, allow_nan=False, indent=2))
    context = click.get_current_context(silent=True)
    if context is not None and isinstance(context.find_root().obj, dict):
        context.find_root().obj[EMITTED] = True
