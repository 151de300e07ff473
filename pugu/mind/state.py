"""States (paper 3.2): the percepts and beliefs of one cycle, indexed.

A `State` is immutable. Its percepts are sorted by type and id, and indexed
by type (so that a rule over a robot and an object costs O(objects), not
O(entities squared)) and by ``(type, id)``; its beliefs are indexed by
predicate and then by ids. Successor states are new objects.

The indexes generated rules read (`pugu.fast.rulegen`) are the substance of
a percept set: `Percepts.rows` gives each type's ``(id, attribute table)``
pairs and `Percepts.tables` a table by ``(type, id)``; the `Percept` records
are made from them on demand. Successive percept sets of a simulation share
the tables of entities that did not change (`pugu.prediction`), and
`percept_changes` says which values changed, so that inference can reuse
what does not depend on them.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Set
from dataclasses import dataclass
from itertools import chain
from operator import attrgetter
from typing import NamedTuple

from pugu import display
from pugu.lang.syntax import Value
from pugu.mind.beliefs import (
    Belief,
    BeliefKey,
    BeliefRow,
    Percept,
    belief_of,
    new_percept,
    same_value,
)
from pugu.mind.pid import Memory
from pugu.mind.semantics import held, satisfied
from pugu.mind.semantics import negated as negation

Row = tuple[str, Mapping[str, Value]]
"""A percept as generated rules read it: its id and its attribute table."""

_KIND_IDENT = attrgetter("kind", "ident")


Rows = Mapping[str, tuple[Row, ...]]
"""Percept rows by type, each type's sorted by id."""


class Percepts:
    """An immutable set of percepts with indexes by type and by (type, id).

    Its substance is `rows` (each type's ``(id, attribute table)`` pairs,
    sorted by id, types in sorted order) and `tables` (a table by ``(type,
    id)``), which is what generated rules read. The `Percept` records
    (`items`, `by_kind`, `by_ident`) are made from them when first asked
    for, so a simulation step that nobody inspects never builds them. The
    tables must not change once they are in a percept set. Two sets are
    equal when their percepts are.
    """

    __slots__ = (
        "_by_ident",
        "_by_kind",
        "_columns",
        "_hash",
        "_items",
        "_plain",
        "_rows",
        "_tables",
    )

    def __init__(
        self,
        rows: Rows,
        tables: Mapping[tuple[str, str], Mapping[str, Value]],
        *,
        plain: bool | None = None,
        columns: Mapping[str, object] | None = None,
    ):
        self._rows = rows
        self._tables = tables
        self._by_kind: dict[str, tuple[Percept, ...]] | None = None
        self._by_ident: dict[tuple[str, str], Percept] | None = None
        self._items: tuple[Percept, ...] | None = None
        self._hash: int | None = None
        self._plain = plain
        self._columns = None if columns is None else dict(columns)

    @staticmethod
    def of(percepts: Iterable[Percept]) -> Percepts:
        """Index `percepts`, sorted by type then id."""
        items = tuple(sorted(percepts, key=_KIND_IDENT))
        kinds: dict[str, list[Percept]] = {}
        for percept in items:
            group = kinds.get(percept.kind)
            if group is None:
                kinds[percept.kind] = [percept]
            else:
                group.append(percept)
        made = Percepts(
            {kind: tuple((p.ident, p.table) for p in g) for kind, g in kinds.items()},
            {(p.kind, p.ident): p.table for p in items},
        )
        made._by_kind = {kind: tuple(group) for kind, group in kinds.items()}
        made._items = items
        return made

    @property
    def rows(self) -> Rows:
        """Each type's ``(id, attribute table)`` pairs, sorted by id."""
        return self._rows

    @property
    def tables(self) -> Mapping[tuple[str, str], Mapping[str, Value]]:
        """The attribute table of each ``(type, id)``."""
        return self._tables

    @property
    def by_kind(self) -> Mapping[str, tuple[Percept, ...]]:
        """The percepts of each type, sorted by id."""
        found = self._by_kind
        if found is None:
            found = self._by_kind = {
                kind: tuple(_percept(kind, ident, table) for ident, table in group)
                for kind, group in self._rows.items()
            }
        return found

    @property
    def by_ident(self) -> Mapping[tuple[str, str], Percept]:
        """The percept of each ``(type, id)``."""
        found = self._by_ident
        if found is None:
            found = self._by_ident = {(p.kind, p.ident): p for p in self.items}
        return found

    @property
    def items(self) -> tuple[Percept, ...]:
        """Every percept, sorted by type then id."""
        found = self._items
        if found is None:
            found = self._items = tuple(chain.from_iterable(self.by_kind.values()))
        return found

    @property
    def columns(self) -> Mapping[str, object]:
        """The fast tier's columns of this set's wide types (`pugu.fast.columns`).

        A set the fast tier made from columns has its rows and tables of
        those types as `pugu.mind.deferred` mappings over them, made when
        first read; a set it made columns from keeps them (`keep_columns`),
        as it keeps its hash.
        """
        return self._columns or {}

    def keep_columns(self, kind: str, columns: object) -> None:
        """Keep the fast tier's columns of `kind`, made from these percepts."""
        if self._columns is None:
            self._columns = {}
        self._columns[kind] = columns

    @property
    def plain(self) -> bool:
        """Whether every value is a float or a symbol (found once per set).

        The Python API lets ints and bools through; the fast tier's
        simulation loop leaves percept sets with them to the reference.
        """
        found = self._plain
        if found is None:
            found = self._plain = all(
                type(value) is float or type(value) is str
                for table in self._tables.values()
                for value in table.values()
            )
        return found

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Percepts):
            return NotImplemented
        return self is other or self.items == other.items

    def __hash__(self) -> int:
        found = self._hash
        if found is None:
            found = self._hash = hash(self.items)
        return found

    def __repr__(self) -> str:
        return f"Percepts({self.items!r})"

    def __reduce__(self) -> tuple[type[Percepts], tuple[Rows, object]]:
        # Only the substance: a cached hash is valid in this process alone.
        return (Percepts, (dict(self._rows), dict(self._tables)))

    def of_kind(self, kind: str) -> tuple[Percept, ...]:
        """Every percept of type `kind`, sorted by id."""
        return self.by_kind.get(kind, ())

    def get(self, kind: str, ident: str) -> Percept | None:
        """The percept of type `kind` with id `ident`, if present."""
        return self.by_ident.get((kind, ident))


def _percept(kind: str, ident: str, table: Mapping[str, Value]) -> Percept:
    """The record of one row (its attributes sorted by name)."""
    return new_percept(kind, ident, tuple(sorted(table.items())), table)


BeliefTables = Mapping[str, dict[tuple[str, ...], BeliefRow]]
"""Beliefs by predicate, each predicate's by ids: ``{predicate: {ids: row}}``."""


@dataclass(frozen=True, slots=True, repr=False)
class Beliefs:
    """An immutable set of beliefs, one per key, indexed by predicate and ids.

    Its substance is `tables`: each predicate's beliefs (predicates in
    sorted order, none empty) as a dictionary from ids to the belief's row,
    the flat tuple ``(predicate, ids, veracity, name, value, ...)`` that
    generated rules make and read by position (`BeliefRow`), in sorted order
    of ids. Generated rules look a belief up in two steps, predicate then
    ids, so inference makes no key per belief and no flat index. The
    `Belief` records that `get`, iteration and `with_predicate` give are
    made from the rows when asked for, as `Percepts` makes its `Percept`
    records: a simulated state that nobody inspects never builds them.
    Two sets are equal when their beliefs are.
    """

    tables: BeliefTables

    @staticmethod
    def of(beliefs: Mapping[BeliefKey, Belief]) -> Beliefs:
        """Index `beliefs`, sorted by key."""
        tables: dict[str, dict[tuple[str, ...], BeliefRow]] = {}
        for (predicate, ids), belief in beliefs.items():
            table = tables.get(predicate)
            if table is None:
                tables[predicate] = {ids: belief.row()}
            else:
                table[ids] = belief.row()
        return Beliefs.of_tables(tables)

    @staticmethod
    def snapshot(tables: BeliefTables) -> Beliefs:
        """The beliefs in `tables` now (the caller goes on changing the tables)."""
        return Beliefs.of_tables({name: dict(t) for name, t in tables.items()})

    @staticmethod
    def of_tables(
        tables: Mapping[str, dict[tuple[str, ...], BeliefRow]],
        ordered: Set[str] = frozenset(),
    ) -> Beliefs:
        """Index beliefs given as one table per predicate (ids to row).

        The tables of `ordered` predicates already hold their ids in sorted
        order and are kept as they are (they must not change afterwards);
        the others are sorted into new tables.
        """
        indexed: dict[str, dict[tuple[str, ...], BeliefRow]] = {}
        for predicate in sorted(tables):
            table = tables[predicate]
            if not table:
                continue
            if predicate in ordered or len(table) == 1:
                indexed[predicate] = table
            else:
                indexed[predicate] = {ids: table[ids] for ids in sorted(table)}
        return new_beliefs(indexed)

    def __len__(self) -> int:
        return sum(map(len, self.tables.values()))

    def __iter__(self) -> Iterator[Belief]:
        rows = chain.from_iterable(t.values() for t in self.tables.values())
        return map(belief_of, rows)

    def __repr__(self) -> str:
        return f"Beliefs({list(self)!r})"

    def get(self, key: BeliefKey) -> Belief | None:
        """The belief with `key`, if inferred."""
        table = self.tables.get(key[0])
        row = None if table is None else table.get(key[1])
        return None if row is None else belief_of(row)

    def veracity(self, key: BeliefKey) -> float:
        """The veracity of `key`; an absent belief has veracity 0."""
        table = self.tables.get(key[0])
        return held(None if table is None else table.get(key[1]))

    def with_predicate(self, predicate: str) -> tuple[Belief, ...]:
        """The beliefs of `predicate`, sorted by key."""
        table = self.tables.get(predicate)
        return () if table is None else tuple(map(belief_of, table.values()))


_SET_TABLES = Beliefs.__dict__["tables"].__set__


def new_beliefs(tables: BeliefTables) -> Beliefs:
    """The `Beliefs` of these tables, made as fast as `new_percept` makes a percept.

    `tables` must be as `Beliefs.tables` says: predicates in sorted order,
    none empty, each table's ids in sorted order.
    """
    beliefs: Beliefs = _NEW(Beliefs)
    _SET_TABLES(beliefs, tables)
    return beliefs


_NEW = object.__new__


class State(NamedTuple):
    """One cycle's percepts and the beliefs inferred from them.

    `memory` is what PID skills' intentions remember from the cycle before
    (`pugu.mind.pid`); it is empty unless a PID skill applied.
    """

    percepts: Percepts
    beliefs: Beliefs
    memory: Memory = ()

    def satisfied(
        self, key: BeliefKey, threshold: float, negated: bool = False
    ) -> bool:
        """Whether `key` (or its negation) holds at `threshold` or above."""
        veracity = self.beliefs.veracity(key)
        return satisfied(negation(veracity) if negated else veracity, threshold)

    def __str__(self) -> str:
        return display.text("state_text", self)

    def _repr_html_(self) -> str:
        return display.html("state_html", self)

    def _repr_pretty_(self, printer: object, cycle: bool) -> None:
        display.pretty(printer, "state_text", self)


# ------------------------------------------------------- percepts that change

EntityAttr = tuple[str, str, str]
"""An entity attribute: ``(type, id, attribute)``."""

Changes = tuple[Set[str], Set[tuple[str, str]]]
"""What differs between two percept sets: the types whose attribute names
changed, and the ``(type, attribute)`` pairs whose values changed."""


def percept_changes(old: Percepts, new: Percepts) -> Changes | None:
    """What differs from `old` to `new`, or None if their entities differ.

    Values compare exactly (`same_value`): ``0.0`` and ``-0.0`` differ,
    since a rule may carry either into a belief. Tables shared by the two
    sets are not compared.
    """
    if list(old.rows) != list(new.rows):
        return None
    kinds: set[str] = set()
    attributes: set[tuple[str, str]] = set()
    for kind, group in old.rows.items():
        others = new.rows[kind]
        if group is others:
            continue
        if len(group) != len(others):
            return None
        for (ident, table), (other, now) in zip(group, others, strict=True):
            if ident != other:
                return None
            if table is now:
                continue
            if table.keys() != now.keys():
                kinds.add(kind)  # attribute names changed
                continue
            for name, value in table.items():
                after = now[name]
                if value is not after and not same_value(value, after):
                    attributes.add((kind, name))
    return frozenset(kinds), frozenset(attributes)
