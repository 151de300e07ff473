"""Wide types as columns: one numpy array per attribute, for the simulation loop.

A type with many entities (`pugu.fast.simulation.WIDE` or more: a field of
rocks)
costs the scalar loop (`pugu.fast.loop`) a Python pass per entity for each
rule that ranges over it, a copied attribute table per moved entity and a
belief row per entity, every simulated state. With the type's entities as
`Columns` (their ids in row order, each float attribute an array, each
symbol attribute a tuple), the rules over it run as numpy operations on
whole columns (`pugu.fast.columnrules`), the processes' changes add up
column by column (`Changes`), and a state's percept rows and belief rows
of the type are made only when something reads them: the state's indexes
are `pugu.mind.deferred` mappings over the columns. Values are those of
the scalar loop to the bit (`pugu.fast.columnexpr` says why).

numpy is imported here alone, and only a run over a wide type imports this
module, so a command that never simulates a wide scene never loads numpy.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from itertools import compress, repeat
from typing import Any, cast

import numpy as np

from pugu.fast.decline import Decline
from pugu.lang.syntax import Value
from pugu.mind.beliefs import BeliefRow
from pugu.mind.semantics import still
from pugu.mind.state import Row

Array = Any  # a one-dimensional float64 numpy array (numpy's stubs are optional)


class Columns:
    """The entities of one type in one state: ids, float columns, symbol columns.

    Every entity has the same attribute names (a type whose entities differ
    stays on the scalar loop). A `Columns` never changes once made; the
    next state's shares the arrays of the attributes that did not change.
    """

    __slots__ = (
        "_equal",
        "_lives",
        "_rows",
        "_tables",
        "attrs",
        "floats",
        "ids",
        "index",
        "kind",
        "symbols",
    )

    def __init__(
        self,
        kind: str,
        ids: tuple[str, ...],
        attrs: tuple[str, ...],
        floats: dict[str, Array],
        symbols: dict[str, tuple[str, ...]],
        equal: dict[tuple[str, Value], Array] | None = None,
        index: dict[str, int] | None = None,
        lives: dict[int, tuple[Array, Array | None]] | None = None,
    ) -> None:
        self.kind = kind
        self.ids = ids
        self.index = {i: n for n, i in enumerate(ids)} if index is None else index
        self.attrs = attrs
        self.floats = floats
        self.symbols = symbols
        self._equal = {} if equal is None else equal  # symbols never change in a run
        self._rows: tuple[Row, ...] | None = None
        self._tables: dict[str, dict[str, Value]] = {}
        self._lives = {} if lives is None else lives  # masks of `equal`: their rows

    @staticmethod
    def of(kind: str, rows: Sequence[Row]) -> Columns | None:
        """The columns of a type's rows; None if the entities' attributes differ."""
        attrs = tuple(rows[0][1])
        names = set(attrs)
        if any(table.keys() != names for _, table in rows):
            return None
        floats: dict[str, Array] = {}
        symbols: dict[str, tuple[str, ...]] = {}
        for attr in attrs:
            values = [table[attr] for _, table in rows]
            kinds = set(map(type, values))
            if kinds == {float}:
                floats[attr] = np.array(values, dtype=np.float64)
            elif kinds == {str}:
                symbols[attr] = tuple(str(v) for v in values)
            else:
                return None
        return Columns(kind, tuple(i for i, _ in rows), attrs, floats, symbols)

    def column(self, attr: str) -> Array | None:
        """The float column `attr`; None if no entity has it.

        Raises:
            Decline: if its values are symbols (a rule would use them as values).
        """
        found = self.floats.get(attr)
        if found is None and attr in self.symbols:
            raise Decline(f"symbols in column {attr}")
        return found

    def equal(self, attr: str, value: Value) -> Array | bool:
        """Which entities' `attr` is `value` (False for all if none has it)."""
        key = (attr, value)
        found = self._equal.get(key)
        if found is None:
            if attr in self.symbols:
                found = np.array([v == value for v in self.symbols[attr]], dtype=bool)
            elif attr in self.floats:
                found = self.floats[attr] == value  # a symbol equals no float
            else:
                return False
            self._equal[key] = found
        return found

    def live(self, mask: Array | bool) -> Array | None:
        """The rows of the entities `mask` keeps (None when it keeps all).

        The rows of a mask kept from one state to the next (a test of
        symbols, `equal`) are found once.
        """
        if mask is True:
            return None
        found = self._lives.get(id(mask))
        if found is not None and found[0] is mask:
            return found[1]
        chosen = _mask(mask, len(self.ids))
        every = chosen is True or bool(np.all(chosen))
        rows = None if every else np.flatnonzero(chosen)
        if any(mask is kept for kept in self._equal.values()):
            self._lives[id(mask)] = (mask, rows)
        return rows

    def changed(self, floats: dict[str, Array]) -> Columns:
        """These columns with `floats` replacing some float columns."""
        return Columns(
            self.kind,
            self.ids,
            self.attrs,
            {**self.floats, **floats},
            self.symbols,
            self._equal,
            self.index,
            self._lives,
        )

    def rows(self) -> tuple[Row, ...]:
        """The percept rows ``(id, table)``, made once (tables in attribute order)."""
        found = self._rows
        if found is None:
            values = [
                self.floats[a].tolist() if a in self.floats else self.symbols[a]
                for a in self.attrs
            ]
            made = self._tables
            tables = map(dict, map(zip, repeat(self.attrs), zip(*values, strict=True)))
            found = self._rows = tuple(
                (i, made.get(i) or t) for i, t in zip(self.ids, tables, strict=True)
            )
        return found

    def table(self, ident: str) -> dict[str, Value] | None:
        """One entity's attribute table (the one `rows` holds, once made)."""
        found = self._tables.get(ident)
        if found is None:
            row = self.index.get(ident)
            if row is None:
                return None
            if self._rows is not None:  # the table the rows hold
                return cast(dict[str, Value], self._rows[row][1])
            found = self._tables[ident] = {
                a: self.floats[a][row].item()
                if a in self.floats
                else self.symbols[a][row]
                for a in self.attrs
            }
        return found


class Changes:
    """The processes' changes to one wide type in one cycle, column by column.

    `add` sums a change onto each chosen entity's total as the scalar loop's
    ``_D[key] = _Dget(key, 0.0) + value`` does; `touched` tells the entities
    some change reached, for each attribute.
    """

    __slots__ = ("size", "sums", "touched")

    def __init__(self, size: int) -> None:
        self.size = size
        self.sums: dict[str, Array] = {}
        self.touched: dict[str, Array] = {}

    def add(self, attr: str, chosen: Array | bool, value: Array | float) -> None:
        """Add `value` to `attr`'s totals of the `chosen` entities."""
        chosen = _mask(chosen, self.size)
        old = self.sums.get(attr)
        try:
            sums: Array
            if old is None:
                sums = 0.0 + value
                if chosen is not True:
                    sums = np.where(chosen, sums, 0.0)
                self.sums[attr] = np.broadcast_to(sums, self.size)
                self.touched[attr] = chosen
            else:
                sums = old + value
                if chosen is not True:
                    sums = np.where(chosen, sums, old)
                self.sums[attr] = sums
                self.touched[attr] = _union(self.touched[attr], chosen)
        except FloatingPointError as error:
            raise Decline(str(error)) from error

    def moving(self) -> bool:
        """Whether a change that reached an entity is not still (`semantics.still`).

        `still` holds for the largest change if it holds for every one.
        """
        for attr, sums in self.sums.items():  # finite sums: no NaN to compare
            touched = self.touched[attr]
            reached = sums if touched is True else sums[touched]
            if len(reached) and not still(float(np.abs(reached).max())):
                return True
        return False

    def applied(self, columns: Columns) -> tuple[Columns, list[tuple[str, str]]]:
        """The columns after the changes, and the ``(type, attribute)`` pairs changed.

        Raises:
            Decline: for a change to an attribute no entity has as a number.
        """
        floats: dict[str, Array] = {}
        for attr, sums in self.sums.items():
            old = columns.floats.get(attr)
            if old is None:
                raise Decline(f"a change to {attr}, not a float column")
            touched = self.touched[attr]
            try:  # a total that is not finite raises
                if touched is True:
                    floats[attr] = old + sums
                elif touched.any():
                    floats[attr] = np.where(touched, old + sums, old)
            except FloatingPointError as error:
                raise Decline(str(error)) from error
        pairs = [(columns.kind, attr) for attr in floats]
        return (columns.changed(floats) if floats else columns), pairs


def _mask(chosen: Array | bool, size: int) -> Array | bool:
    """`chosen` as True (every entity) or a mask over all `size` entities."""
    if chosen is True or isinstance(chosen, np.ndarray) and chosen.shape == (size,):
        return chosen
    return np.broadcast_to(bool(chosen), size)


def _union(first: Array | bool, second: Array | bool) -> Array | bool:
    if first is True or second is True:
        return True
    return first | second


class BeliefColumns:
    """One predicate's beliefs from columns: runs of rows, one per outer match.

    Each run is ``(ids before, chosen, veracities, (name, values), ...)``:
    the entity of row ``i`` is believed when ``chosen[i]``, with ids ``ids
    before + (its id,)``. Its length is the number of beliefs.
    """

    __slots__ = ("count", "ids", "index", "predicate", "runs")

    def __init__(self, predicate: str, columns: Columns) -> None:
        self.predicate = predicate
        self.ids = columns.ids
        self.index = columns.index
        self.runs: list[tuple[Any, ...]] = []
        self.count = 0

    def __len__(self) -> int:
        return self.count

    def add(
        self,
        before: tuple[str, ...],
        chosen: Array | bool,
        veracity: Array | float,
        attrs: tuple[tuple[str, Any], ...],
    ) -> int:
        """Add one run of beliefs; the number added."""
        chosen = _mask(chosen, len(self.ids))
        if chosen is True:
            chosen = np.ones(len(self.ids), dtype=bool)
        found = int(np.count_nonzero(chosen))
        if found:
            self.runs.append((before, chosen, veracity, attrs))
            self.count += found
        return found

    def subset(
        self, keys: frozenset[tuple[str, ...]]
    ) -> dict[tuple[str, ...], BeliefRow]:
        """The beliefs with `keys` (those there are), as a table."""
        table: dict[tuple[str, ...], BeliefRow] = {}
        index = self.index
        for key in sorted(keys):
            row = index.get(key[-1]) if key else None
            if row is None:
                continue
            for before, chosen, veracity, attrs in self.runs:
                if before == key[:-1] and chosen[row]:
                    fields: list[Any] = [self.predicate, key, _item(veracity, row)]
                    for name, values in attrs:
                        fields += [name, _item(values, row)]
                    table[key] = tuple(fields)
        return table

    def table(self) -> dict[tuple[str, ...], BeliefRow]:
        """The beliefs as a predicate's table (ids to row), in run order."""
        table: dict[tuple[str, ...], BeliefRow] = {}
        for before, chosen, veracity, attrs in self.runs:
            keys = [(*before, ident) for ident in compress(self.ids, chosen)]
            fields: list[Iterator[Any]] = [
                repeat(self.predicate),
                iter(keys),
                _chosen(veracity, chosen, len(keys)),
            ]
            for name, values in attrs:
                fields += [repeat(name), _chosen(values, chosen, len(keys))]
            table.update(zip(keys, zip(*fields, strict=False), strict=True))
        return table


def _item(values: Array | Value, row: int) -> Value:
    """One entity's value (a Python float), or a scalar as it is."""
    if isinstance(values, np.ndarray):
        return (values[row] if values.ndim else values).item()  # type: ignore[no-any-return]
    if isinstance(values, np.generic):  # a numpy scalar, as a Python one
        return values.item()  # type: ignore[no-any-return]
    return values


def _chosen(values: Array | Value, chosen: Array, count: int) -> Iterator[Any]:
    """The chosen entities' values (Python floats), or a scalar repeated."""
    if isinstance(values, np.ndarray):
        if values.ndim:
            listed: list[Any] = values[chosen].tolist()
            return iter(listed)
        values = values.item()
    elif isinstance(values, np.generic):  # a numpy scalar, as a Python one
        values = values.item()
    return repeat(values, count)
