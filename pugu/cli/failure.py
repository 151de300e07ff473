"""A failed command's error as one JSON object, for ``--json`` (issue 24).

A command given ``--json`` that fails on bad input still prints its message
on standard error, and prints on standard output one object a script can
read: ``{"error": {"message", "file", "line", "column", "code"}}`` with the
schema and pugu versions. The code is the checker's (``E107``) when the
checker refused the file, else the code ``pugu check`` gives the error's
kind (``E001`` to ``E004``), or null for another error (an evaluation
error, a usage error). The exit code is
the same as without ``--json``.
"""

from __future__ import annotations

import click

from pugu.cli.options import emit_json
from pugu.errors import PugError


def error_json(error: PugError) -> None:
    """Print `error` as the ``error`` object of a ``--json`` command."""
    span = error.span
    emit_json(
        {
            "error": {
                "message": error.message,
                "file": span.file if span else None,
                "line": span.line if span else None,
                "column": span.col if span else None,
                "code": error.code or _kind_code(error),
            }
        }
    )


def _kind_code(error: PugError) -> str | None:
    """The code ``pugu check`` gives an error of the reader, builder or loader."""
    from pugu.errors import (
        PugDefinitionError,
        PugResourceError,
        PugScenarioError,
        PugSyntaxError,
    )
    from pugu.kb.check import error_code  # here: only a failed command asks

    kinds = (PugSyntaxError, PugDefinitionError, PugScenarioError, PugResourceError)
    return error_code(error) if isinstance(error, kinds) else None


def usage_json(error: click.ClickException) -> None:
    """Print a usage error (a bad option, a missing argument) as an ``error`` object."""
    emit_json(
        {
            "error": {
                "message": error.format_message(),
                "file": None,
                "line": None,
                "column": None,
                "code": None,
            }
        }
    )
