"""`pugu.records.record` makes what ``@dataclass(frozen=True, slots=True)`` makes.

Each record class below is checked against the same class made by
`dataclasses.dataclass`: construction (positional, keyword, defaults,
factories, kw_only), the errors of a wrong call, repr, equality, hash values,
immutability, slots, pickling, copying and the `dataclasses` functions.
"""

from __future__ import annotations

import copy
import dataclasses
import pickle
from dataclasses import FrozenInstanceError, dataclass, field
from typing import Any, ClassVar

import pytest

from pugu.records import record


def _point(make: Any, name: str) -> Any:
    class Point:
        """A point with a label that equality ignores."""

        x: float
        y: float = 0.0
        label: str = field(default="", compare=False, repr=False)
        tags: tuple[str, ...] = field(default_factory=tuple)

    Point.__qualname__ = Point.__name__ = name  # module-level, for pickle
    return make(Point)


def _event(make: Any) -> tuple[Any, Any]:
    class Base:
        """A base with a class constant."""

        kind: ClassVar[str] = "base"
        step: int

    base = make(Base)

    class Moved(base):  # type: ignore[misc, valid-type]
        """A subclass adding fields."""

        kind: ClassVar[str] = "moved"
        dx: float
        note: str = "none"

    return base, make(Moved)


DATACLASS = dataclass(frozen=True, slots=True)
KW_DATACLASS = dataclass(frozen=True, slots=True, kw_only=True)
Ref = _point(DATACLASS, "Ref")
Rec = _point(record, "Rec")
RefBase, RefMoved = _event(KW_DATACLASS)
RecBase, RecMoved = _event(record(kw_only=True))

CALLS: list[tuple[tuple[Any, ...], dict[str, Any]]] = [
    ((1.0,), {}),
    ((1.0, 2.0), {}),
    ((1.0,), {"label": "a"}),
    ((), {"x": 3.0}),
]
CALLS += [((1.0, 2.0, "b", ("t",)), {}), ((float("nan"),), {"y": -0.0})]


@pytest.mark.parametrize(("args", "kwargs"), CALLS)
def test_a_record_is_the_dataclass(
    args: tuple[Any, ...], kwargs: dict[str, Any]
) -> None:
    ref, rec = Ref(*args, **kwargs), Rec(*args, **kwargs)
    assert repr(rec) == repr(ref).replace("Ref", "Rec")
    assert hash(rec) == hash(ref)
    assert dataclasses.astuple(rec) == dataclasses.astuple(ref) or args[0] != args[0]
    assert rec == Rec(*args, **kwargs) or args[0] != args[0]
    assert rec == rec
    assert rec.__slots__ == ref.__slots__ and not hasattr(rec, "__dict__")
    assert Rec.__match_args__ == Ref.__match_args__


def test_equality_ignores_what_compare_false_marks() -> None:
    assert Rec(1.0, label="a") == Rec(1.0, label="b")
    assert Rec(1.0) != Rec(2.0)
    assert Rec(1.0) != Ref(1.0)
    assert Rec(1.0).__eq__(Ref(1.0)) is NotImplemented


def test_a_record_is_frozen() -> None:
    point = Rec(1.0)
    with pytest.raises(FrozenInstanceError, match="cannot assign to field 'x'"):
        point.x = 2.0
    with pytest.raises(FrozenInstanceError, match="cannot delete field 'x'"):
        del point.x


def test_pickles_copies_and_dataclass_functions() -> None:
    point = Rec(1.0, 2.0, "a", ("t",))
    assert pickle.loads(pickle.dumps(point)) == point
    assert copy.copy(point) == point and copy.deepcopy(point).label == "a"
    assert dataclasses.replace(point, y=5.0) == Rec(1.0, 5.0, "", ("t",))
    assert dataclasses.asdict(point) == {
        "x": 1.0,
        "y": 2.0,
        "label": "a",
        "tags": ("t",),
    }
    assert [f.name for f in dataclasses.fields(Rec)] == ["x", "y", "label", "tags"]
    assert Rec(1.0).tags == () and Rec(1.0).tags is not None


@pytest.mark.parametrize(
    ("args", "kwargs"),
    [((), {}), ((1.0, 2.0, "a", (), 5), {}), ((1.0,), {"x": 2.0}), ((1.0,), {"z": 1})],
)
def test_a_wrong_call_fails_as_the_dataclass(
    args: tuple[Any, ...], kwargs: dict[str, Any]
) -> None:
    with pytest.raises(TypeError):
        Ref(*args, **kwargs)
    with pytest.raises(TypeError):
        Rec(*args, **kwargs)


def test_inherited_keyword_only_records() -> None:
    ref, rec = RefMoved(step=1, dx=0.5), RecMoved(step=1, dx=0.5)
    assert repr(rec) == repr(ref).replace("Ref", "Rec")
    assert hash(rec) == hash(ref) and rec.kind == "moved"
    assert [f.name for f in dataclasses.fields(rec)] == ["step", "dx", "note"]
    with pytest.raises(TypeError):
        RecMoved(1, 0.5)
    assert RecBase(step=2) != RecMoved(step=2, dx=0.0)


def test_a_record_keeps_the_methods_its_body_defines() -> None:
    @record
    class Named:
        """A record with its own repr."""

        name: str

        def __repr__(self) -> str:
            return f"<{self.name}>"

    assert repr(Named("a")) == "<a>" and hash(Named("a")) == hash(("a",))


@record(order=True)
class Ranked:
    """An ordered record."""

    rank: int
    name: str = field(compare=False)


RefRanked: Any = dataclass(frozen=True, slots=True, order=True)(
    type("RefRanked", (), {"__annotations__": {"rank": "int", "name": "str"}})
)


def test_an_ordered_record_orders_as_the_dataclass() -> None:
    values = [Ranked(3, "c"), Ranked(1, "a"), Ranked(2, "b"), Ranked(1, "z")]
    assert [r.name for r in sorted(values)] == ["a", "z", "b", "c"]
    assert Ranked(1, "a") <= Ranked(1, "b") and Ranked(2, "a") > Ranked(1, "a")
    assert Ranked(2, "a") >= Ranked(2, "b") and not Ranked(1, "a") < Ranked(1, "b")
    with pytest.raises(TypeError):
        assert Ranked(1, "a") < RefRanked(2, "b")


def test_a_record_without_eq_compares_by_identity() -> None:
    @record(eq=False)
    class Box:
        """A record compared by identity."""

        value: int

    one = Box(1)
    assert one == one and one != Box(1) and hash(one) == object.__hash__(one)
    with pytest.raises(ValueError, match="eq must be true"):
        record(eq=False, order=True)(type("Bad", (), {}))


def test_a_field_outside_init_gets_its_default_as_the_dataclass() -> None:
    def lazy(make: Any) -> Any:
        class Lazy:
            """A record with a cache outside ``__init__``."""

            name: str
            cache: list[int] = field(default_factory=list, init=False, compare=False)
            note: str = field(default="n", init=False)

        return make(Lazy)

    ref, rec = lazy(DATACLASS)("a"), lazy(record)("a")
    assert (rec.name, rec.cache, rec.note) == (ref.name, ref.cache, ref.note)
    assert repr(rec).endswith(repr(ref).split(".")[-1])
    with pytest.raises(TypeError):
        lazy(record)("a", [])
    with pytest.raises(TypeError):
        lazy(record)("a", note="m")
