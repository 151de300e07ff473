"""Diagnostics: what the checker says about a knowledge or problem file.

Unlike errors, diagnostics are collected, so ``pugu check`` reports every
problem at once. Each has a severity, a stable code (for scripts and for
silencing), a message in the form "what is wrong: expected what", and the
span it is about.
"""

from __future__ import annotations

from enum import StrEnum

from pugu.errors import PugError
from pugu.lang.span import Span
from pugu.records import record


class Severity(StrEnum):
    """Errors stop a file from loading; warnings do not."""

    ERROR = "error"
    WARNING = "warning"


@record
class Diagnostic:
    """One finding of the checker."""

    severity: Severity
    code: str
    message: str
    span: Span | None

    def render(self) -> str:
        """``file:line:col: severity[code]: message`` with the source line and caret."""
        head = f"{self.severity}[{self.code}]: {self.message}"
        if self.span is None:
            return head
        return f"{self.span.location()}: {head}\n{self.span.excerpt()}"

    def to_json(self) -> dict[str, object]:
        """The diagnostic as ``{file, line, column, severity, code, message}``.

        ``end_line`` and ``end_column`` say where its span ends (the column
        just past it, as ``column`` is 1-based); null without a span.
        """
        span = self.span
        return {
            "file": span.file if span else None,
            "line": span.line if span else None,
            "column": span.col if span else None,
            "end_line": span.end_line if span else None,
            "end_column": span.end_col if span else None,
            "severity": self.severity.value,
            "code": self.code,
            "message": self.message,
        }

    @staticmethod
    def from_error(error: PugError, code: str) -> Diagnostic:
        """A reader or builder error as an error diagnostic."""
        return Diagnostic(Severity.ERROR, code, error.message, error.span)
