"""How the fast tier says no: `Decline`, which its doors turn into the reference.

The fast tier takes what it supports and declines the rest: knowledge whose
generated code could not be written, a state it cannot represent (ints or
bools from the Python API), more beliefs than the limit, and any fault in
the user's arithmetic (a division by zero, an overflow, a symbol where a
number belongs) raised inside generated code. The reference engines then
do the same work and report such a fault as the located error they always
give, so the fast tier never has to word one.

`as_decline` draws the line between a fault and a bug. An exception counts
as a fault of the user's knowledge, and becomes `Decline`, when it is a
pugu error, or when it is an arithmetic, value, type or lookup error (or a
recursion too deep) raised by a line of generated code, of an
expression's builtins (`pugu.expr`) or of what generated rules call at run
time (`pugu.fast.ruleruntime`). Anything else (a name or attribute error,
an assertion, an exception raised in the fast tier's other Python or in
code it calls) is a bug and propagates, so tests see it.
"""

from __future__ import annotations

from pathlib import Path
from types import TracebackType

import pugu.expr
from pugu.errors import PugError


class Decline(Exception):
    """The fast tier does not take this case: the door runs the reference path."""


_FAULTS = (ArithmeticError, ValueError, TypeError, LookupError, RecursionError)
"""What a rule's arithmetic or lookups can raise in generated code."""

GENERATED = "<pugu "
"""How the file names of generated code start (`pugu.expr.codegen.define`)."""

_EXPRESSIONS = str(Path(pugu.expr.__file__).parent)
_RUNTIME = str(Path(__file__).with_name("ruleruntime.py"))


def as_decline(error: Exception) -> Decline:
    """`error`, raised inside the fast tier, as a `Decline`; a bug is raised again.

    A door's fast side catches what its work raises and raises this, so
    that only `Decline` leaves the fast tier::

        except Decline:
            raise
        except Exception as error:
            raise as_decline(error) from error
    """
    if isinstance(error, PugError):
        return Decline(str(error))
    if isinstance(error, _FAULTS) and raised_by_rules(error.__traceback__):
        return Decline(f"{type(error).__name__}: {error}")
    raise error


def raised_by_rules(traceback: TracebackType | None) -> bool:
    """Whether the innermost frame is generated code, an expression or its runtime."""
    if traceback is None:
        return False
    while traceback.tb_next is not None:
        traceback = traceback.tb_next
    name = traceback.tb_frame.f_code.co_filename
    return (
        name.startswith(GENERATED)
        or name == _RUNTIME
        or str(Path(name).parent) == _EXPRESSIONS
    )
