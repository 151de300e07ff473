"""One error family for everything pugu reports about its input or its limits.

Every error that reaches a user is a `PugError`. When it knows where the
problem is in a source file, it carries the `Span` and renders as
``file:line:col: message`` followed by the source line and a caret.
"""

from __future__ import annotations

from pugu.lang.span import Span
from pugu.start import stop_exit_code


class PugError(Exception):
    """Root of every error pugu raises about input, definitions or limits."""

    exit_code = 2

    def __init__(
        self, message: str, span: Span | None = None, code: str | None = None
    ) -> None:
        super().__init__(message)
        self.message = message
        self.span = span
        self.code = code  # the checker's code (E107, ...) when it made the error

    def render(self) -> str:
        """The full message: location, text, and the source line with a caret."""
        if self.span is None:
            return f"error: {self.message}"
        return f"{self.span.location()}: {self.message}\n{self.span.excerpt()}"

    def __str__(self) -> str:
        return self.render()


class PugSyntaxError(PugError):
    """The text is not a well-formed s-expression file."""


class PugDefinitionError(PugError):
    """A form is well-formed but does not define a valid rule or scenario."""


class PugEvaluationError(PugError):
    """An expression failed while it was evaluated (bad operand, domain error)."""


class PugScenarioError(PugError):
    """A problem file cannot be used: missing knowledge file, bad settings."""


class PugResourceError(PugError):
    """A documented limit was reached (file size, nesting depth, steps, nodes)."""

    exit_code = 3


class PugInterrupted(KeyboardInterrupt):
    """A run was stopped by a signal: SIGINT (Ctrl-C) or SIGTERM.

    A `KeyboardInterrupt`, not a `PugError`: it is not a fault of the input,
    and code that catches ``Exception`` must let it through. The exit code
    follows the shell's convention, 128 plus the signal number (130, 143).
    """

    def __init__(self, signum: int, name: str) -> None:
        super().__init__(f"interrupted by {name}")
        self.signum = signum
        self.name = name
        self.exit_code = stop_exit_code(signum)

    def __str__(self) -> str:
        return f"interrupted by {self.name}"
