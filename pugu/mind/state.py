"""States (paper 3.2): the percepts and beliefs of one cycle, indexed.

A `State` is immutable. Its percepts are sorted by type and id, and indexed
by type (so that a rule over a robot and an object costs O(objects), not
O(entities squared)) and by ``(type, id)``; its beliefs are indexed by key
and by predicate. Successor states are new objects.

The indexes generated rules read (`pugu.kb.rulegen`) are the substance of
a percept set: `Percepts.rows` gives each type's ``(id, attribute table)``
pairs and `Percepts.tables` a table by ``(type, id)``; the `Percept` records
are made from them on demand. Successive percept sets of a simulation share
the tables of entities that did not change (`pugu.prediction`), and
`percept_changes` says which values changed, so that inference can reuse
what does not depend on them.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Set
from dataclasses import dataclass, field
from itertools import chain
from operator import attrgetter
from typing import NamedTuple

from pugu.lang.syntax import Value
from pugu.mind.beliefs import Belief, BeliefKey, Percept, new_percept, same_value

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

    __slots__ = ("_by_ident", "_by_kind", "_hash", "_items", "_rows", "_tables")

    def __init__(
        self, rows: Rows, tables: Mapping[tuple[str, str], Mapping[str, Value]]
    ):
        self._rows = rows
        self._tables = tables
        self._by_kind: dict[str, tuple[Percept, ...]] | None = None
        self._by_ident: dict[tuple[str, str], Percept] | None = None
        self._items: tuple[Percept, ...] | None = None
        self._hash: int | None = None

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


@dataclass(frozen=True, slots=True)
class Beliefs:
    """An immutable set of beliefs, one per key, indexed by predicate."""

    by_key: Mapping[BeliefKey, Belief]
    by_predicate: Mapping[str, tuple[Belief, ...]] = field(compare=False, repr=False)

    @staticmethod
    def of(beliefs: Mapping[BeliefKey, Belief]) -> Beliefs:
        """Index `beliefs`, sorted by key."""
        tables: dict[str, dict[BeliefKey, Belief]] = {}
        for key, belief in beliefs.items():
            table = tables.get(key[0])
            if table is None:
                tables[key[0]] = {key: belief}
            else:
                table[key] = belief
        return Beliefs.of_tables(tables)

    @staticmethod
    def of_tables(
        tables: Mapping[str, Mapping[BeliefKey, Belief]],
        ordered: Set[str] = frozenset(),
        groups: Mapping[str, tuple[Belief, ...]] | None = None,
    ) -> Beliefs:
        """Index beliefs given as one table per predicate (key to belief).

        The tables of `ordered` predicates already hold their keys in sorted
        order; the others are sorted. `groups` may give some predicates'
        beliefs already as their sorted tuple (their tables in key order).
        """
        by_key: dict[BeliefKey, Belief] = {}
        by_predicate: dict[str, tuple[Belief, ...]] = {}
        for predicate in sorted(tables):
            table = tables[predicate]
            if not table:
                continue
            group = None if groups is None else groups.get(predicate)
            if group is None and (predicate in ordered or len(table) == 1):
                group = tuple(table.values())
            if group is None:
                keys = sorted(table)
                group = tuple(map(table.__getitem__, keys))
                by_key.update(zip(keys, group, strict=True))
            else:
                by_key.update(table)
            by_predicate[predicate] = group
        return Beliefs(by_key, by_predicate)

    def __len__(self) -> int:
        return len(self.by_key)

    def __iter__(self) -> Iterator[Belief]:
        return iter(self.by_key.values())

    def get(self, key: BeliefKey) -> Belief | None:
        """The belief with `key`, if inferred."""
        return self.by_key.get(key)

    def veracity(self, key: BeliefKey) -> float:
        """The veracity of `key`; an absent belief has veracity 0."""
        belief = self.by_key.get(key)
        return 0.0 if belief is None else belief.veracity

    def with_predicate(self, predicate: str) -> tuple[Belief, ...]:
        """The beliefs of `predicate`, sorted by key."""
        return self.by_predicate.get(predicate, ())


class State(NamedTuple):
    """One cycle's percepts and the beliefs inferred from them."""

    percepts: Percepts
    beliefs: Beliefs

    def satisfied(
        self, key: BeliefKey, threshold: float, negated: bool = False
    ) -> bool:
        """Whether `key` (or its negation) holds at `threshold` or above."""
        veracity = self.beliefs.veracity(key)
        return (1.0 - veracity if negated else veracity) >= threshold

    def _repr_html_(self) -> str:
        from pugu.trace.html import state_html

        return state_html(self)

    def _repr_pretty_(self, printer: object, cycle: bool) -> None:
        from pugu.trace.html import pretty, state_text

        pretty(printer, state_text(self))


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
