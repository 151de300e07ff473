"""Options and output shared by the commands: ``--set``, ``--json``, loading."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from typing import Any, TypeVar

import click

from pugu import __version__
from pugu.domains import resolve
from pugu.kb.load import Problem, load_problem
from pugu.settings import parse_assignment

F = TypeVar("F", bound=Callable[..., Any])

SCHEMA_VERSION = 1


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


def load(scenario: str, sets: Sequence[str]) -> Problem:
    """The problem a command-line argument names, with ``--set`` applied."""
    overrides = [parse_assignment(text) for text in sets]
    return load_problem(resolve(scenario), overrides)


def inputs(problem: Problem) -> list[dict[str, str]]:
    """The files a problem was read from, with their content hashes."""
    return [{"file": f.path.name, "sha256": f.sha256} for f in problem.files]


def emit_json(payload: dict[str, Any]) -> None:
    """Print `payload` as JSON: sorted keys, no NaN, with a schema version."""
    body = {"schema_version": SCHEMA_VERSION, "pugu_version": __version__, **payload}
    click.echo(json.dumps(body, sort_keys=True, allow_nan=False, indent=2))
