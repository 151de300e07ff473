"""What column rules and the loop over columns call at run time (their namespace).

Column rules (`pugu.fast.columnrules`, through `pugu.fast.columnexpr`)
read a column for the entities of an index (`at`), narrow them (`live`,
`spread`), choose per entity (`choose`, `both`, `either`), run math
functions (`math_functions`, `each`) and emit utilities (`emits`). `NAMES`
is what the loop over columns adds to the loop's namespace.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from functools import partial
from itertools import repeat
from typing import Any

import numpy as np

from pugu.fast.columns import Array, BeliefColumns, Changes, _mask
from pugu.fast.columnstate import (
    column_beliefs,
    column_percepts,
    columns_of,
    split,
    subsets,
)
from pugu.fast.decline import Decline as Decline  # what a column rule raises
from pugu.lang.syntax import Value


def emits(
    ids: tuple[str, ...], chosen: Array | bool, values: Array | float
) -> Iterator[tuple[str, float]]:
    """``(id, value)`` of each chosen entity whose value is not zero, in row order."""
    if isinstance(values, np.ndarray) and values.ndim:
        hits = np.flatnonzero(chosen & (values != 0.0))
        if not len(hits):
            return iter(())
        return zip([ids[i] for i in hits.tolist()], values[hits].tolist(), strict=True)
    value = values.item() if isinstance(values, (np.ndarray, np.generic)) else values
    if value == 0.0:
        return iter(())
    hits = np.flatnonzero(np.broadcast_to(chosen, len(ids)))
    return ((ids[i], value) for i in hits.tolist())


def at(values: Array | Value, index: Array | None) -> Array | Value:
    """A column's values for the entities of `index` (all for None); a scalar as is."""
    if index is None or not isinstance(values, np.ndarray):
        return values
    return values[index]


def live(mask: Array | bool, size: int) -> Array | None:
    """The rows of the entities `mask` keeps (None when it keeps all)."""
    chosen = _mask(mask, size)
    if chosen is True or bool(np.all(chosen)):
        return None
    return np.flatnonzero(chosen)


def spread(
    values: Array | Value, index: Array | None, size: int, fill: Any = 0.0
) -> Array:
    """Values for the entities of `index`, as a column over all (`fill` elsewhere)."""
    if index is None:
        if isinstance(values, np.ndarray) and values.shape == (size,):
            return values
        return np.full(size, values)
    out = np.full(size, fill, dtype=bool if fill is False else np.float64)
    out[index] = values
    return out


def choose(
    test: Array | bool,
    index: Array | None,
    then: Callable[[Array | None], Any],
    orelse: Callable[[Array | None], Any],
) -> Array | Value:
    """``then`` for the entities (of `index`) that pass `test`, ``orelse`` for the rest.

    Each branch is computed for its own entities alone, as the scalar path
    computes ``a if test else b``.
    """
    if not isinstance(test, np.ndarray) or test.ndim == 0:
        return then(index) if test else orelse(index)
    rows = np.arange(len(test)) if index is None else index
    out = np.empty(len(test), dtype=np.float64)
    out[test] = then(rows[test])
    out[~test] = orelse(rows[~test])
    return out


def both(
    first: Array | bool, index: Array | None, second: Callable[[Array | None], Any]
) -> Array | bool:
    """``first and second`` per entity, `second` computed where `first` holds."""
    return _logic(first, index, second, True)


def either(
    first: Array | bool, index: Array | None, second: Callable[[Array | None], Any]
) -> Array | bool:
    """``first or second`` per entity, `second` computed where `first` fails."""
    return _logic(first, index, second, False)


def _logic(
    first: Array | bool,
    index: Array | None,
    second: Callable[[Array | None], Any],
    needs: bool,
) -> Array | bool:
    if not isinstance(first, np.ndarray) or first.ndim == 0:
        return second(index) if bool(first) is needs else bool(first)
    rows = np.arange(len(first)) if index is None else index
    asked = first if needs else ~first
    out = first.copy()
    out[asked] = second(rows[asked])
    return out


def raising() -> None:
    """Make numpy raise on overflow, invalid values and division by zero.

    Underflow is left alone: Python rounds tiny results as numpy does. The
    loop over columns calls it when it starts; `pugu.fast.simulation` runs
    that loop in a context of its own, so the setting ends with it.
    """
    np.seterr(over="raise", invalid="raise", divide="raise", under="ignore")


def each(function: Callable[..., float], *args: Array | float) -> Array:
    """`function` (one of ``math``'s) of each entity's values, as Python computes it.

    Raises:
        Decline: where the function fails for a value (a domain or range error).
    """
    lists = [a.tolist() if isinstance(a, np.ndarray) else None for a in args]
    size = max(len(v) for v in lists if v is not None)
    values = [
        v if v is not None else repeat(a, size)
        for v, a in zip(lists, args, strict=True)
    ]
    try:
        return np.fromiter(map(function, *values), dtype=np.float64, count=size)
    except (ValueError, OverflowError, ZeroDivisionError, TypeError) as error:
        raise Decline(f"{function.__name__}: {error}") from None


_UFUNCS = {
    "sin": np.sin,
    "cos": np.cos,
    "tan": np.tan,
    "asin": np.arcsin,
    "acos": np.arccos,
    "atan2": np.arctan2,
    "exp": np.exp,
    "log": np.log,
}
"""numpy's functions beside Python's ``math`` ones of the same name."""


def _samples(name: str, rng: np.random.Generator) -> list[Array]:
    """Arguments to compare a function on: wide ranges, small ones, edges."""
    if name in ("asin", "acos"):
        values = [rng.uniform(-1.0, 1.0, 4096), np.array([-1.0, -0.0, 0.0, 1.0])]
    elif name == "log":
        values = [np.exp(rng.uniform(-700.0, 700.0, 4096)), rng.uniform(0.0, 2.0, 4096)]
    elif name == "exp":
        values = [rng.uniform(-700.0, 700.0, 4096), rng.uniform(-2.0, 2.0, 4096)]
    else:
        values = [rng.uniform(-s, s, 2048) for s in (1e-3, 1.0, 10.0, 400.0, 1e6)]
        values.append(np.array([0.0, -0.0, np.pi, -np.pi, np.pi / 2]))
    found = np.concatenate(values)
    if name == "atan2":
        return [found, rng.permutation(found)]
    return [found]


def _agrees(name: str, rng: np.random.Generator) -> bool:
    """Whether numpy's function gives Python's values, to the bit, on samples."""
    function = getattr(math, name)
    args = _samples(name, rng)
    ours = _UFUNCS[name](*args).tolist()
    theirs = list(map(function, *(a.tolist() for a in args)))
    return all(
        a == b and math.copysign(1.0, a) == math.copysign(1.0, b)
        for a, b in zip(ours, theirs, strict=True)
    )


def math_functions() -> dict[str, Callable[..., Any]]:
    """The math functions column rules call: numpy's where they agree with Python's.

    Each of numpy's functions is compared with Python's ``math`` function on
    some 10,000 seeded samples when first needed (a numpy built to use its
    own vectorised code rounds differently on a good share of them); where
    any differs, Python's function runs on each value (`each`). The result
    is the same in every run of one installation.
    """
    rng = np.random.default_rng(17)
    chosen: dict[str, Callable[..., Any]] = {}
    for name in sorted(_UFUNCS):
        if _agrees(name, rng):
            chosen[f"_math_{name}"] = _UFUNCS[name]
        else:
            chosen[f"_math_{name}"] = partial(each, getattr(math, name))
    return chosen


NAMES: Mapping[str, object] = {
    "_where": np.where,
    "_cabs": np.abs,
    "_csqrt": np.sqrt,
    "_cfloor": np.floor,
    "_each": each,
    "_emits": emits,
    "_at": at,
    "_live": live,
    "_spread": spread,
    "_choose": choose,
    "_both": both,
    "_either": either,
    "_raising": raising,
    "_truth": bool,
    "_DEG": 180.0 / math.pi,
    "_RAD": math.pi / 180.0,
    "_Changes": Changes,
    "_BeliefColumns": BeliefColumns,
    "_columns_of": columns_of,
    "_split": split,
    "_column_percepts": column_percepts,
    "_column_beliefs": column_beliefs,
    "_subsets": subsets,
}
"""What the loop's columns and column rules call, beside the scalar loop's names."""
