"""How the fast tier says no: `Decline`, which its doors turn into the reference.

The fast tier takes what it supports and declines the rest: knowledge whose
generated code could not be written, a state it cannot represent (ints or
bools from the Python API), more beliefs than the limit, and any fault in
the user's arithmetic (a division by zero, an overflow, a symbol where a
number belongs) raised inside generated code. The reference engines then
do the same work and report such a fault as the located error they always
give, so the fast tier never has to word one.

`declining` draws the line between a fault and a bug. An exception counts
as a fault of the user's knowledge, and becomes `Decline`, when it is a
pugu error, or when it is an arithmetic, value, type or lookup error (or a
recursion too deep) that was raised in generated code or in something
generated code called. Anything else (a name or attribute error, an
assertion, an exception from the fast tier's own Python) is a bug and
propagates, so tests see it.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from types import TracebackType

from pugu.errors import PugError


class Decline(Exception):
    """The fast tier does not take this case: the door runs the reference path."""


_FAULTS = (ArithmeticError, ValueError, TypeError, LookupError, RecursionError)
"""What a rule's arithmetic or lookups can raise in generated code."""

GENERATED = "<pugu "
"""How the file names of generated code start (`pugu.expr.codegen.define`)."""


@contextmanager
def declining() -> Iterator[None]:
    """Turn a fault of the user's knowledge raised inside into `Decline`."""
    try:
        yield
    except Decline:
        raise
    except PugError as error:
        raise Decline(str(error)) from error
    except _FAULTS as error:
        if not through_generated(error.__traceback__):
            raise
        raise Decline(f"{type(error).__name__}: {error}") from error


def through_generated(traceback: TracebackType | None) -> bool:
    """Whether the traceback passes through a frame of generated code."""
    while traceback is not None:
        if traceback.tb_frame.f_code.co_filename.startswith(GENERATED):
            return True
        traceback = traceback.tb_next
    return False
