"""What generated rules call at run time, and how they ask for the reference path.

Generated code (`pugu.fast.rulegen`, `pugu.fast.loop`) runs with an empty
``__builtins__``; besides the builtins' implementations and the user
functions, it has these names (`HELPERS`): the checks that turn a value
into a finite float or a symbol as the evaluators do (`_fin`, `_num`),
accessors of a belief's fields by position, a few Python types and
functions under generated names, and a raiser of `Decline` (``_replay``).
"""

from __future__ import annotations

from collections.abc import Mapping
from operator import itemgetter
from types import MappingProxyType
from typing import Any

from pugu.fast.decline import Decline
from pugu.lang.syntax import Value


def _fin(value: object) -> Value:
    """`pugu.expr.failure.finish` without the message: a finite float or a symbol."""
    if isinstance(value, str):
        return value
    number = float(value)  # type: ignore[arg-type]
    if number - number != 0.0:
        raise Decline
    return number


def _num(value: object) -> float:
    """`_fin` for a value that must be a number (a veracity, utility, control)."""
    found = _fin(value)
    if isinstance(found, str):
        raise Decline
    return found


def _replay() -> None:
    raise Decline


def _attributes(row: tuple[Any, ...]) -> dict[str, Value]:
    """A belief row's attributes by name (generated rules read them so)."""
    return dict(zip(row[3::2], row[4::2], strict=True))


HELPERS: Mapping[str, object] = MappingProxyType(
    {
        "_KeyError": KeyError,
        "_type": type,
        "_float": float,
        "_strt": str,
        "_str": str,
        "_len": len,
        "_fin": _fin,
        "_num": _num,
        "_replay": _replay,
        "_bver": itemgetter(2),  # a belief row's fields, by position
        "_btab": _attributes,
        "_bids": itemgetter(1),
        "_ONE": (None,),
        "_dget": dict.get,
        "_dvals": dict.values,
        "_NOB": {},  # no beliefs: a predicate's table when it has none (never written)
    }
)
