"""Mappings whose values are made when first read: a state's indexes, on demand.

A simulated state that nobody inspects need not hold its percept and belief
rows as Python objects: the fast tier keeps wide types as columns
(`pugu.fast.columns`) and gives the state these mappings, which make a
value from the columns the first time it is read and keep it. They are
read-only `Mapping` s with a fixed key order, so every reader of
`pugu.mind.state.Percepts` and `pugu.mind.state.Beliefs` sees what an
ordinary dictionary would hold.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import Any, Generic, TypeVar

K = TypeVar("K")
V = TypeVar("V")


class Deferred(Mapping[K, V], Generic[K, V]):
    """Keys in a fixed order; some values known, the others made when first read."""

    __slots__ = ("_keys", "_known", "_later")

    def __init__(
        self, keys: Sequence[K], known: dict[K, V], later: dict[K, Callable[[], V]]
    ) -> None:
        self._keys = tuple(keys)
        self._known = known
        self._later = later

    def __getitem__(self, key: K) -> V:
        known = self._known
        if key in known:
            return known[key]
        make = self._later.pop(key)  # KeyError for a key it does not have
        value = known[key] = make()
        return value

    def get(self, key: K, default: Any = None) -> Any:
        """The value of `key` (made if need be), or `default`."""
        try:
            return self[key]
        except KeyError:
            return default

    def __contains__(self, key: object) -> bool:
        return key in self._known or key in self._later

    def __iter__(self) -> Iterator[K]:
        return iter(self._keys)

    def __len__(self) -> int:
        return len(self._keys)

    def __reduce__(self) -> tuple[type[dict[K, V]], tuple[dict[K, V]]]:
        # Pickled (and deep-copied) as the dictionary it stands for.
        return (dict, ({key: self[key] for key in self._keys},))


Rows = Callable[[], Sequence[tuple[str, Mapping[str, Any]]]]
"""How a type's percept rows ``(id, table)`` are made."""


class DeferredTables(Mapping[tuple[str, str], Mapping[str, Any]]):
    """Attribute tables by ``(type, id)``; the tables of some types made on demand.

    The types of `later` have their tables made from their rows (the same
    table objects as the rows hold) when the mapping is iterated; one table
    read alone is made alone by `one` (its type's function of an id, which
    keeps it for the rows). Keys come in order of type (`kinds`), then of
    row.
    """

    __slots__ = ("_kinds", "_known", "_later", "_one")

    def __init__(
        self,
        known: dict[tuple[str, str], Mapping[str, Any]],
        later: dict[str, Rows],
        kinds: Sequence[str],
        one: dict[str, Callable[[str], Mapping[str, Any] | None]] | None = None,
    ) -> None:
        self._known = known
        self._later = later
        self._kinds = tuple(kinds)
        self._one = one or {}

    def _make(self, kind: str) -> None:
        rows = self._later.pop(kind)()
        self._known.update(((kind, ident), table) for ident, table in rows)

    def _all(self) -> dict[tuple[str, str], Mapping[str, Any]]:
        for kind in list(self._later):
            self._make(kind)
        return self._known

    def __getitem__(self, key: tuple[str, str]) -> Mapping[str, Any]:
        found = self._known.get(key)
        if found is None:
            kind = key[0]
            if kind not in self._later:
                raise KeyError(key)
            one = self._one.get(kind)
            found = None if one is None else one(key[1])
            if found is None:
                self._make(kind)
                return self._known[key]
        return found

    def get(self, key: tuple[str, str], default: Any = None) -> Any:
        """The table of `key` (made if need be), or `default`."""
        try:
            return self[key]
        except (KeyError, TypeError, IndexError):
            return default

    def __iter__(self) -> Iterator[tuple[str, str]]:
        known = self._all()
        order = {kind: index for index, kind in enumerate(self._kinds)}
        return iter(sorted(known, key=lambda k: order.get(k[0], len(order))))

    def __len__(self) -> int:
        return len(self._all())

    def __reduce__(self) -> tuple[type[dict[Any, Any]], tuple[dict[Any, Any]]]:
        # Pickled (and deep-copied) as the dictionary it stands for.
        return (dict, ({key: self[key] for key in self},))
