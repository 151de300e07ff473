"""States (paper 3.2): the percepts and beliefs of one cycle, indexed.

A `State` is immutable. Its percepts are sorted by type and id, and indexed
by type (so that a rule over a robot and an object costs O(objects), not
O(entities squared)) and by ``(type, id)``; its beliefs are indexed by key
and by predicate. Successor states are new objects.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field

from pugu.mind.beliefs import Belief, BeliefKey, Percept


@dataclass(frozen=True, slots=True)
class Percepts:
    """An immutable set of percepts with indexes by type and by (type, id)."""

    items: tuple[Percept, ...]
    by_kind: Mapping[str, tuple[Percept, ...]] = field(compare=False, repr=False)
    by_ident: Mapping[tuple[str, str], Percept] = field(compare=False, repr=False)

    @staticmethod
    def of(percepts: Iterable[Percept]) -> Percepts:
        """Index `percepts`, sorted by type then id."""
        items = tuple(sorted(percepts, key=lambda p: (p.kind, p.ident)))
        kinds: dict[str, list[Percept]] = {}
        for percept in items:
            kinds.setdefault(percept.kind, []).append(percept)
        return Percepts(
            items,
            {kind: tuple(group) for kind, group in kinds.items()},
            {(p.kind, p.ident): p for p in items},
        )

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
        ordered = dict(sorted(beliefs.items()))
        groups: dict[str, list[Belief]] = {}
        for belief in ordered.values():
            groups.setdefault(belief.predicate, []).append(belief)
        return Beliefs(ordered, {p: tuple(g) for p, g in groups.items()})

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
