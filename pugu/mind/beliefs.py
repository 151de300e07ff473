"""Percepts and beliefs (paper 3.2): the contents of a state.

A `Percept` is a typed entity with attribute values, as perceived or as
predicted by mental simulation. A `Belief` is an instance of a concept: a
predicate over entity ids, derived attribute values and a veracity in [0, 1].
Both are frozen and hashable; attributes are a tuple of ``(name, value)``
pairs sorted by name, with a dictionary view built once for lookups.
`ground_ids` grounds a belief pattern's ids under variable bindings (the
matcher's, a skill's parameters, a goal's constants).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import field
from itertools import chain
from typing import Any

from pugu.kb.model import Slot
from pugu.lang.syntax import Value
from pugu.mind.semantics import same_value as same_value  # values compare so
from pugu.records import record

BeliefKey = tuple[str, tuple[str, ...]]
"""A belief's identity: its predicate and its entity ids."""


def _format_value(value: Value) -> str:
    return value if isinstance(value, str) else repr(value)


@record
class Percept:
    """A typed entity such as ``(object ^id O1 ^distance 3.0 ^angle 60.0)``."""

    kind: str
    ident: str
    attrs: tuple[tuple[str, Value], ...]
    table: Mapping[str, Value] = field(compare=False, repr=False, hash=False)

    @staticmethod
    def make(kind: str, ident: str, attrs: Mapping[str, Value]) -> Percept:
        """A percept with its attributes sorted by name."""
        items = tuple(sorted(attrs.items()))
        return new_percept(kind, ident, items, dict(items))

    def attr(self, name: str) -> Value | None:
        """The value of attribute `name`, or None when the entity lacks it."""
        return self.table.get(name)

    def replaced(self, values: Mapping[str, Value]) -> Percept:
        """This percept with some attributes set to new values."""
        merged = dict(self.table)
        merged.update(values)
        return Percept.make(self.kind, self.ident, merged)

    def text(self) -> str:
        """``(object ^id O1 ^angle 60.0 ...)``."""
        parts = [self.kind, "^id", self.ident]
        for name, value in self.attrs:
            parts += [f"^{name}", _format_value(value)]
        return f"({' '.join(parts)})"

    def to_json(self) -> dict[str, object]:
        """``{type, id, attributes}``."""
        return {"type": self.kind, "id": self.ident, "attributes": dict(self.attrs)}


_TNEW = tuple.__new__

BeliefRow = tuple[Any, ...]
"""A belief as generated rules make and read it, in one flat tuple:
``(predicate, ids, veracity, name, value, name, value, ...)``, attributes
sorted by name (`Belief.row`, `belief_of`)."""

_BeliefFields = tuple[str, tuple[str, ...], tuple[tuple[str, Value], ...], float]


class Belief(_BeliefFields):
    """An inferred relation with its veracity: ``(robot-at ^id (R1 O1))``.

    A tuple of ``(predicate, ids, attrs, veracity)`` with named fields:
    inference makes flat rows (`BeliefRow`, thousands per state) and
    `pugu.mind.state.Beliefs` makes these records from them when asked for
    (`belief_of`). Equality and hash are the tuple's; `table` makes the
    attributes' dictionary when asked for.
    """

    __slots__ = ()

    def __new__(
        cls,
        predicate: str,
        ids: tuple[str, ...],
        attrs: tuple[tuple[str, Value], ...],
        veracity: float,
    ) -> Belief:
        """A belief from its fields (see `Belief.make` for the usual way)."""
        return _TNEW(cls, (predicate, ids, attrs, veracity))

    def __getnewargs__(self) -> _BeliefFields:
        return (self[0], self[1], self[2], self[3])

    def __repr__(self) -> str:
        return (
            f"Belief(predicate={self[0]!r}, ids={self[1]!r}, attrs={self[2]!r}, "
            f"veracity={self[3]!r})"
        )

    @property
    def predicate(self) -> str:
        """The concept's name."""
        return self[0]

    @property
    def ids(self) -> tuple[str, ...]:
        """The entity ids it relates."""
        return self[1]

    @property
    def attrs(self) -> tuple[tuple[str, Value], ...]:
        """Its attributes as ``(name, value)`` pairs sorted by name."""
        return self[2]

    @property
    def veracity(self) -> float:
        """How true it is, in [0, 1]."""
        return self[3]

    @property
    def table(self) -> Mapping[str, Value]:
        """Its attributes by name (a new dictionary)."""
        return dict(self[2])

    @staticmethod
    def make(
        predicate: str,
        ids: tuple[str, ...],
        attrs: Mapping[str, Value],
        veracity: float,
    ) -> Belief:
        """A belief with its attributes sorted by name."""
        items = tuple(sorted(attrs.items()))
        return _TNEW(Belief, (predicate, ids, items, veracity))

    def row(self) -> BeliefRow:
        """This belief as a row (`BeliefRow`)."""
        return (self[0], self[1], self[3], *chain.from_iterable(self[2]))

    @property
    def key(self) -> BeliefKey:
        """``(predicate, ids)``: one belief per key in a state."""
        return (self.predicate, self.ids)

    def attr(self, name: str) -> Value | None:
        """The value of attribute `name`, or None."""
        for found, value in self[2]:
            if found == name:
                return value
        return None

    def text(self) -> str:
        """``(robot-at ^id (R1 O1))``, without attribute values."""
        return key_text(self.key)

    def to_json(self) -> dict[str, object]:
        """``{predicate, id, veracity, attributes, text}``."""
        return {
            "predicate": self.predicate,
            "id": list(self.ids),
            "veracity": self.veracity,
            "attributes": dict(self.attrs),
            "text": self.text(),
        }


def belief_of(row: BeliefRow) -> Belief:
    """The `Belief` record of a row (`BeliefRow`)."""
    attrs = tuple(zip(row[3::2], row[4::2], strict=True))
    return _TNEW(Belief, (row[0], row[1], attrs, row[2]))


def key_text(key: BeliefKey) -> str:
    """A belief key as written: ``(robot-at ^id (R1 O1))``."""
    predicate, ids = key
    if len(ids) == 1:
        return f"({predicate} ^id {ids[0]})"
    return f"({predicate} ^id ({' '.join(ids)}))"


def ground_ids(
    ids: tuple[Slot, ...], env: Mapping[str, Value]
) -> tuple[str, ...] | None:
    """The entity ids of a belief pattern under `env`, or None if one is unbound."""
    names: list[str] = []
    for slot in ids:
        value = slot.const if slot.var is None else env.get(slot.var)
        if value is None:
            return None
        names.append(str(value))
    return tuple(names)


# Records the engines build on every cycle skip the frozen dataclass's
# ``__init__`` (one ``object.__setattr__`` lookup and call per field) and
# write their slots directly, which is what that ``__init__`` does.
_NEW = object.__new__
_SET_KIND, _SET_IDENT, _SET_PATTRS, _SET_PTABLE = (
    Percept.__dict__[name].__set__ for name in ("kind", "ident", "attrs", "table")
)


def new_percept(
    kind: str,
    ident: str,
    attrs: tuple[tuple[str, Value], ...],
    table: Mapping[str, Value],
) -> Percept:
    """The `Percept` that `Percept.make` gives, from fields in canonical form.

    `attrs` must be sorted by name and `table` be their dictionary.
    """
    percept: Percept = _NEW(Percept)
    _SET_KIND(percept, kind)
    _SET_IDENT(percept, ident)
    _SET_PATTRS(percept, attrs)
    _SET_PTABLE(percept, table)
    return percept
