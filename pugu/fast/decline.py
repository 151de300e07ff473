"""How the fast tier says no: `Decline`, which its doors turn into the reference.

The fast tier takes what it supports and declines the rest: knowledge whose
generated code could not be written, a state it cannot represent (ints or
bools from the Python API), more beliefs than the limit, and any fault in
the user's arithmetic (a division by zero, an overflow, a symbol where a
number belongs) raised inside generated code. The reference engines then
do the same work and report such a fault as the located error they always
give, so the fast tier never has to word one. It also declines every sampled
run (`decline_sampled`): the reference engines draw its numbers, so a
sampled future is defined once.

`as_decline` draws the line between a fault and a bug. An exception counts
as a fault of the user's knowledge, and becomes `Decline`, when it is a
pugu error, or when it is an arithmetic, value, type or lookup error (or a
recursion too deep) raised while generated code runs (a frame of it is on
the traceback) and not by pugu's own Python: the line that raised it is
generated code, an expression's builtins (`pugu.expr`), what generated
rules call at run time (`pugu.fast.ruleruntime`), or code outside pugu (a
number type from the Python API, such as `fractions.Fraction`, does its
arithmetic in Python). Anything else (a name or attribute error, an
assertion, an exception raised by the rest of pugu's Python, the fast
tier's included) is a bug and propagates, so tests see it.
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
_PACKAGE = Path(pugu.expr.__file__).parent.parent
_RUNTIME = str(Path(__file__).with_name("ruleruntime.py"))


def decline_sampled(sampled: bool) -> None:
    """Decline a sampled run (``plan-samples``): the reference simulates it."""
    if sampled:
        raise Decline("a sampled run is simulated by the reference engines")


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
    """Whether a fault was raised while generated code ran, by no code of pugu's own.

    The traceback must pass through generated code, and its innermost
    frame be generated code, an expression's builtins, the rules' runtime,
    or outside the pugu package.
    """
    through = False
    name = ""
    while traceback is not None:
        name = traceback.tb_frame.f_code.co_filename
        through = through or name.startswith(GENERATED)
        traceback = traceback.tb_next
    return through and not _own(name)


def _own(name: str) -> bool:
    """Whether the file `name` is pugu's own Python that no rule's value runs."""
    if name.startswith(GENERATED) or name == _RUNTIME:
        return False
    path = Path(name)
    return path.is_relative_to(_PACKAGE) and str(path.parent) != _EXPRESSIONS
