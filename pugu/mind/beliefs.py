"""Percepts and beliefs (paper 3.2): the contents of a state.

A `Percept` is a typed entity with attribute values, as perceived or as
predicted by mental simulation. A `Belief` is an instance of a concept: a
predicate over entity ids, derived attribute values and a veracity in [0, 1].
Both are frozen and hashable; attributes are a tuple of ``(name, value)``
pairs sorted by name, with a dictionary view built once for lookups.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from pugu.lang.syntax import Value

BeliefKey = tuple[str, tuple[str, ...]]
"""A belief's identity: its predicate and its entity ids."""


def _format_value(value: Value) -> str:
    return value if isinstance(value, str) else repr(value)


@dataclass(frozen=True, slots=True)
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
        return Percept(kind, ident, items, dict(items))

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


@dataclass(frozen=True, slots=True)
class Belief:
    """An inferred relation with its veracity: ``(robot-at ^id (R1 O1))``."""

    predicate: str
    ids: tuple[str, ...]
    attrs: tuple[tuple[str, Value], ...]
    veracity: float
    table: Mapping[str, Value] = field(compare=False, repr=False, hash=False)

    @staticmethod
    def make(
        predicate: str,
        ids: tuple[str, ...],
        attrs: Mapping[str, Value],
        veracity: float,
    ) -> Belief:
        """A belief with its attributes sorted by name."""
        items = tuple(sorted(attrs.items()))
        return Belief(predicate, ids, items, veracity, dict(items))

    @property
    def key(self) -> BeliefKey:
        """``(predicate, ids)``: one belief per key in a state."""
        return (self.predicate, self.ids)

    def attr(self, name: str) -> Value | None:
        """The value of attribute `name`, or None."""
        return self.table.get(name)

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


def key_text(key: BeliefKey) -> str:
    """A belief key as written: ``(robot-at ^id (R1 O1))``."""
    predicate, ids = key
    if len(ids) == 1:
        return f"({predicate} ^id {ids[0]})"
    return f"({predicate} ^id ({' '.join(ids)}))"
