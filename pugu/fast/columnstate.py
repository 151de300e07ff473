"""Percept sets and beliefs over columns: what a loop over wide types reads, makes.

`columns_of` gives a wide type's `pugu.fast.columns.Columns` from a state
(those it was made from, or new ones from its rows; `columnable` says
whether they can be made); `split` the other types' rows and tables;
`column_percepts` and `column_beliefs` the next state's percepts and
beliefs, whose wide parts are `pugu.mind.deferred` mappings made when
first read; `subsets` the belief tables the skills and the target read.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any

from pugu.fast.columns import BeliefColumns, Columns
from pugu.fast.decline import Decline
from pugu.lang.syntax import Value
from pugu.mind.beliefs import BeliefRow
from pugu.mind.deferred import Deferred, DeferredTables
from pugu.mind.state import Percepts, Row, new_beliefs


def columns_of(percepts: Percepts, kind: str) -> Columns:
    """The columns of `kind` in `percepts` (those it was made from, if any).

    Raises:
        Decline: if the type's entities differ in attribute names or types.
    """
    made = percepts.columns.get(kind)
    if isinstance(made, Columns):
        return made
    rows = percepts.rows.get(kind, ())
    found = Columns.of(kind, rows) if rows else None
    if found is None:
        raise Decline(f"entities of {kind} differ")
    percepts.keep_columns(kind, found)  # the next run from this state reads them
    return found


def columnable(percepts: Percepts, kind: str) -> bool:
    """Whether the type's entities can be columns (the same names, one type each).

    The columns made to tell are kept with the percepts for `columns_of`.
    """
    try:
        columns_of(percepts, kind)
    except Decline:
        return False
    return True


def split(
    percepts: Percepts, wide: frozenset[str]
) -> tuple[dict[str, Any], dict[Any, Any]]:
    """The rows and tables of `percepts` without the `wide` types."""
    rows = {k: v for k, v in percepts.rows.items() if k not in wide}
    tables = {k: v for kind, group in rows.items() for k, v in _keyed(kind, group)}
    return rows, tables


def _keyed(kind: str, group: Sequence[Row]) -> Iterator[tuple[Any, Any]]:
    return (((kind, ident), table) for ident, table in group)


def column_percepts(
    rows: dict[str, tuple[Row, ...]],
    tables: dict[tuple[str, str], Mapping[str, Value]],
    columns: Sequence[Columns],
) -> Percepts:
    """A percept set of scalar rows and tables and the `columns`, made on demand."""
    made = {c.kind: c for c in columns}
    kinds = sorted({*rows, *made})
    all_rows: Deferred[str, tuple[Row, ...]] = Deferred(
        kinds, dict(rows), {k: made[k].rows for k in made}
    )
    all_tables = DeferredTables(
        dict(tables),
        {k: made[k].rows for k in made},
        kinds,
        {k: made[k].table for k in made},
    )
    return Percepts(all_rows, all_tables, plain=True, columns=made)


def column_beliefs(tables: Mapping[str, Any]) -> Any:
    """The beliefs of predicate tables, some of them `BeliefColumns` (made on demand).

    `tables` holds the predicates in sorted order, none empty; a predicate
    of `unordered` is sorted by ids when made.
    """
    names = list(tables)
    known = {n: t for n, t in tables.items() if not isinstance(t, BeliefColumns)}
    later = {
        n: _sorted_table(t) for n, t in tables.items() if isinstance(t, BeliefColumns)
    }
    return new_beliefs(Deferred(names, known, later))


def _sorted_table(
    columns: BeliefColumns,
) -> Callable[[], dict[tuple[str, ...], BeliefRow]]:
    def made() -> dict[tuple[str, ...], BeliefRow]:
        table = columns.table()
        keys = list(table)
        if keys != sorted(keys):
            return {k: table[k] for k in sorted(keys)}
        return table

    return made


def subsets(
    tables: Mapping[str, Any],
    lookups: Mapping[str, frozenset[tuple[str, ...]] | None] | None,
) -> dict[str, Any]:
    """The tables the skills and the target read.

    Of a predicate from columns, only the beliefs they may look up (all of
    them where `lookups` says None).
    """
    found: dict[str, Any] = {}
    for name in tables:
        table = tables[name]
        if isinstance(table, BeliefColumns):
            keys = None if lookups is None else lookups.get(name, frozenset())
            table = table.table() if keys is None else table.subset(keys)
        found[name] = table
    return found
