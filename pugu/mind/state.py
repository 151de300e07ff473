"""States (paper 3.2): the percepts and beliefs of one cycle, indexed.

A `State` is immutable. Its percepts are sorted by type and id, and indexed
by type (so that a rule over a robot and an object costs O(objects), not
O(entities squared)) and by ``(type, id)``; its beliefs are indexed by key
and by predicate. Successor states are new objects.

The indexes generated rules read (`pugu.kb.rulegen`) are built with the
state: `Percepts.rows` gives each type's ``(id, attribute table)`` pairs.
Successive percept sets of a simulation share every percept that did not
change (`Percepts.replacing`), and `percept_changes`, `deltas_added` and
`values_written` say exactly which values changed, so that inference can
reuse what does not depend on them.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Set
from dataclasses import dataclass, field
from itertools import chain
from math import copysign as _copysign
from operator import attrgetter

from pugu.lang.syntax import Value
from pugu.mind.beliefs import Belief, BeliefKey, Percept, new_percept, same_value

Row = tuple[str, Mapping[str, Value]]
"""A percept as generated rules read it: its id and its attribute table."""

_KIND_IDENT = attrgetter("kind", "ident")
_IDENT = attrgetter("ident")
_TABLE = attrgetter("table")


@dataclass(frozen=True, slots=True)
class Percepts:
    """An immutable set of percepts with indexes by type and by (type, id)."""

    items: tuple[Percept, ...]
    by_kind: Mapping[str, tuple[Percept, ...]] = field(compare=False, repr=False)
    by_ident: Mapping[tuple[str, str], Percept] = field(compare=False, repr=False)
    rows: Mapping[str, tuple[Row, ...]] = field(
        default_factory=dict, compare=False, repr=False
    )

    @staticmethod
    def of(percepts: Iterable[Percept]) -> Percepts:
        """Index `percepts`, sorted by type then id."""
        return Percepts.of_sorted(tuple(sorted(percepts, key=_KIND_IDENT)))

    @staticmethod
    def of_sorted(items: tuple[Percept, ...]) -> Percepts:
        """Index `items`, which are already sorted by type then id."""
        kinds: dict[str, list[Percept]] = {}
        for percept in items:
            group = kinds.get(percept.kind)
            if group is None:
                kinds[percept.kind] = [percept]
            else:
                group.append(percept)
        return Percepts(
            items,
            {kind: tuple(group) for kind, group in kinds.items()},
            {(p.kind, p.ident): p for p in items},
            {kind: tuple((p.ident, p.table) for p in g) for kind, g in kinds.items()},
        )

    def replacing(self, new: Mapping[str, Mapping[str, Percept]]) -> Percepts:
        """These percepts with new versions of some (by type, then id).

        Every percept in `new` must replace one of the same type and id here;
        only the indexes of the types that change are rebuilt.
        """
        if not new:
            return self
        by_kind, rows = dict(self.by_kind), dict(self.rows)
        by_ident = dict(self.by_ident)
        for kind, changed in new.items():
            old = by_kind[kind]
            if len(changed) == len(old):  # every percept of the type changed
                group = tuple(map(changed.__getitem__, map(_IDENT, old)))
            else:
                get = changed.get
                group = tuple([get(p.ident, p) for p in old])
            by_kind[kind] = group
            rows[kind] = tuple(zip(map(_IDENT, group), map(_TABLE, group), strict=True))
            for ident, percept in changed.items():
                by_ident[(kind, ident)] = percept
        items = tuple(chain.from_iterable(by_kind.values()))
        return Percepts(items, by_kind, by_ident, rows)

    def of_kind(self, kind: str) -> tuple[Percept, ...]:
        """Every percept of type `kind`, sorted by id."""
        return self.by_kind.get(kind, ())

    def get(self, kind: str, ident: str) -> Percept | None:
        """The percept of type `kind` with id `ident`, if present."""
        return self.by_ident.get((kind, ident))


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
    ) -> Beliefs:
        """Index beliefs given as one table per predicate (key to belief).

        The tables of `ordered` predicates already hold their keys in sorted
        order; the others are sorted (in one pass when they nearly are).
        """
        by_key: dict[BeliefKey, Belief] = {}
        by_predicate: dict[str, tuple[Belief, ...]] = {}
        for predicate in sorted(tables):
            table = tables[predicate]
            if not table:
                continue
            if predicate in ordered or len(table) == 1:
                by_key.update(table)
                by_predicate[predicate] = tuple(table.values())
                continue
            keys = sorted(table)
            group = tuple(map(table.__getitem__, keys))
            by_key.update(zip(keys, group, strict=True))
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


@dataclass(frozen=True, slots=True)
class State:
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

Changes = tuple[frozenset[str], frozenset[tuple[str, str]]]
"""What differs between two percept sets: the types whose attribute names
changed, and the ``(type, attribute)`` pairs whose values changed."""

Replaced = dict[str, dict[str, Percept]]
"""New versions of some percepts, by type, then id (see `Percepts.replacing`)."""


def percept_changes(old: Percepts, new: Percepts) -> Changes | None:
    """What differs from `old` to `new`, or None if their entities differ.

    Values compare exactly (`same_value`): ``0.0`` and ``-0.0`` differ,
    since a rule may carry either into a belief.
    """
    if len(old.items) != len(new.items):
        return None
    kinds: set[str] = set()
    attributes: set[tuple[str, str]] = set()
    for before, after in zip(old.items, new.items, strict=True):
        if before is after:
            continue
        if before.kind != after.kind or before.ident != after.ident:
            return None
        if len(before.attrs) != len(after.attrs):
            kinds.add(before.kind)
            continue
        for (name, value), (other, now) in zip(before.attrs, after.attrs, strict=True):
            if name != other:
                kinds.add(before.kind)
                break
            if value is not now and not same_value(value, now):
                attributes.add((before.kind, name))
    return frozenset(kinds), frozenset(attributes)


def grouped(
    values: Mapping[EntityAttr, float],
) -> dict[tuple[str, str], dict[str, float]]:
    """Entity-attribute values grouped by entity, ``(type, id)``, in order."""
    found: dict[tuple[str, str], dict[str, float]] = {}
    for (kind, ident, attr), value in values.items():
        entity = found.get((kind, ident))
        if entity is None:
            found[(kind, ident)] = {attr: value}
        else:
            entity[attr] = value
    return found


def deltas_added(
    find: Callable[[tuple[str, str]], Percept | None],
    deltas: Mapping[EntityAttr, float],
    new: Replaced,
    attributes: set[tuple[str, str]],
) -> bool:
    """Add `deltas` to the percepts `find` gives, into `new` and `attributes`.

    A percept whose values all stay the same is left out. Returns False,
    having changed nothing it was given, when a delta names an unknown
    entity or a missing or non-float attribute, or a sum is not finite.
    """
    # Each entity's sums, its merged table made only when a value changes.
    found: dict[tuple[str, str], list[Percept | dict[str, Value] | None]] = {}
    changed: list[tuple[str, str]] = []
    for (kind, ident, attr), delta in deltas.items():
        entity = (kind, ident)
        entry = found.get(entity)
        if entry is None:
            percept = find(entity)
            if percept is None:
                return False
            entry = found[entity] = [percept, None]
        table = entry[0].table  # type: ignore[union-attr]
        old = table.get(attr)
        if type(old) is not float or type(delta) is not float:
            return False
        total = old + delta
        if total - total != 0.0:
            return False
        if total == old and (
            total != 0.0 or _copysign(1.0, total) == _copysign(1.0, old)
        ):
            continue
        merged = entry[1]
        if merged is None:
            merged = entry[1] = dict(table)
        merged[attr] = total  # type: ignore[index]
        changed.append((kind, attr))
    for (kind, ident), (_, merged) in found.items():
        if merged is not None:
            items = tuple(merged.items())  # type: ignore[union-attr]
            percept = new_percept(kind, ident, items, merged)  # type: ignore[arg-type]
            group = new.get(kind)
            if group is None:
                new[kind] = {ident: percept}
            else:
                group[ident] = percept
    attributes.update(changed)
    return True


def values_written(
    percept: Percept, values: Mapping[str, float]
) -> tuple[Percept, list[str]] | None:
    """`percept` with `values` written in and the names that differ, or None.

    None when every value is the same (`same_value`) as the one it has.
    """
    table = percept.table
    differ = [a for a, v in values.items() if not same_value(table.get(a, ""), v)]
    if not differ:
        return None
    merged = dict(table)
    merged.update(values)
    if len(merged) != len(percept.attrs):  # a new attribute: sort the names
        return Percept.make(percept.kind, percept.ident, merged), differ
    items = tuple(merged.items())
    return new_percept(percept.kind, percept.ident, items, merged), differ
