"""`record`: a frozen, slotted dataclass whose methods are not compiled at import.

``@record`` (or ``@record(kw_only=True)``, and ``eq`` and ``order`` as for
`dataclass`) makes the class that ``@dataclass(frozen=True, slots=True)``
(with the same ``kw_only``, ``eq`` and ``order``) makes: a
real dataclass (`dataclasses.fields`, `replace` and `asdict` read it), with
``__slots__``, ``__match_args__``, an ``__init__`` taking the fields (the
defaults and default factories of `dataclasses.field` included), a
``__repr__`` of the fields with ``repr=True``, ``__eq__`` and ``__hash__``
over the fields with ``compare=True`` (the same tuple the dataclass compares
and hashes, so the same hash values; with ``eq=False``, neither), with
``order=True`` the four orderings over that tuple, assignment and deletion raising
`dataclasses.FrozenInstanceError`, and pickling and copying.

The difference is the cost of defining it. On Python 3.11 `dataclass`
writes each of those six methods as source text and compiles it, about
1 ms per class; a command that loads ninety records pays 0.1 s before it
does any work (issue 17). `record` asks `dataclass` only for the fields and
the slots and gives each class the same six methods as closures over its
field names, made without compiling anything. What does not carry over:
``__dataclass_params__`` describes what `dataclass` was asked for (no
methods, not frozen), the ``__init__``'s signature is ``(*args, **kwargs)``
for `inspect`, a record without a docstring gets ``Name(field, ...)`` (not
the signature `dataclass` writes with `inspect`, which compiles the
tokenizer's regular expressions), and the checks are the records' own (a
record may not extend a frozen `dataclass`, nor a `dataclass` a record).

``__init__`` stores each field through its slot's descriptor, about as fast
as the dataclass's compiled one for a call with every field positional and
about 2.5 times slower with keywords or defaults; ``__eq__`` and
``__hash__`` are about 2 times slower (a microsecond). So the records made
by the thousand per file read (the reader's atoms, lists and spans) or
hashed and compared per simulated step (states, steps, beliefs) stay plain
dataclasses or hand-written classes.
"""

from __future__ import annotations

import dataclasses
import operator
import reprlib
from collections.abc import Callable
from dataclasses import FrozenInstanceError
from operator import attrgetter
from typing import Any, TypeVar, cast, dataclass_transform, overload

T = TypeVar("T", bound=type)

_MISSING = dataclasses.MISSING


def _key(names: tuple[str, ...]) -> Callable[[Any], tuple[Any, ...]]:
    """The tuple of `names`' values, as the dataclass's ``(self.a, self.b)``."""
    if len(names) > 1:
        return attrgetter(*names)
    if names:
        one = attrgetter(names[0])
        return lambda self: (one(self),)
    return lambda self: ()


def _init(made: type) -> Callable[..., None]:
    """An ``__init__`` binding the fields as the dataclass's would.

    Each field is stored through its slot's own descriptor: a call with every
    field positional is about as fast as the dataclass's compiled
    ``__init__``; keywords and defaults go through `_binder`, slower.
    """
    every = dataclasses.fields(made)
    known = [f for f in every if f.init]
    positional = tuple(f.name for f in known if not f.kw_only)
    names = positional + tuple(f.name for f in known if f.kw_only)
    slot = {f.name: getattr(made, f.name).__set__ for f in every}
    puts = tuple(slot[name] for name in names)
    fixed = [(slot[f.name], make) for f in every if (make := _fixed(f)) is not None]
    bind = _binder(made.__qualname__, known, positional)
    every_positional = len(puts) if positional == names else -1

    def __init__(self: Any, *args: Any, **kwargs: Any) -> None:
        if kwargs or len(args) != every_positional:
            args = tuple(bind(args, kwargs))
        for put, value in zip(puts, args):  # noqa: B905 (bind made them equal)
            put(self, value)
        for put, make in fixed:
            put(self, make())

    return __init__


def _binder(
    qualname: str, known: list[dataclasses.Field[Any]], positional: tuple[str, ...]
) -> Callable[[tuple[Any, ...], dict[str, Any]], list[Any]]:
    """The values of a call's arguments, in field order, or the dataclass's error."""
    names = positional + tuple(f.name for f in known if f.kw_only)
    defaults = {f.name: f.default for f in known if f.default is not _MISSING}
    factories = {
        f.name: f.default_factory for f in known if f.default_factory is not _MISSING
    }
    where = f"{qualname}.__init__()"

    def bind(args: tuple[Any, ...], kwargs: dict[str, Any]) -> list[Any]:
        if len(args) > len(positional):
            raise TypeError(
                f"{where} takes {len(positional) + 1} positional arguments but "
                f"{len(args) + 1} were given"
            )
        twice = [name for name in positional[: len(args)] if name in kwargs]
        if twice:
            raise TypeError(f"{where} got multiple values for argument {twice[0]!r}")
        values = list(args)
        for name in names[len(args) :]:
            if name in kwargs:
                values.append(kwargs.pop(name))
            elif name in defaults:
                values.append(defaults[name])
            elif name in factories:
                values.append(factories[name]())
            else:
                raise TypeError(f"{where} missing required argument: {name!r}")
        if kwargs:
            raise TypeError(
                f"{where} got an unexpected keyword argument {next(iter(kwargs))!r}"
            )
        return values

    return bind


def _fixed(f: dataclasses.Field[Any]) -> Callable[[], Any] | None:
    """What ``__init__`` sets a field outside its parameters (``init=False``) to."""
    if f.init:
        return None
    if f.default is not _MISSING:
        value = f.default
        return lambda: value
    if f.default_factory is not _MISSING:
        return f.default_factory
    return None  # left unset, as the dataclass leaves it


def _repr(names: tuple[str, ...]) -> Callable[[Any], str]:
    """A ``__repr__`` as the dataclass's: ``Name(a=1, b='x')``."""

    @reprlib.recursive_repr()
    def __repr__(self: Any) -> str:
        shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in names)
        return f"{self.__class__.__qualname__}({shown})"

    return __repr__


def _compare(names: tuple[str, ...]) -> tuple[Callable[..., Any], Callable[..., int]]:
    """``__eq__`` and ``__hash__`` over the tuple of `names`' values."""
    key = _key(names)

    def __eq__(self: Any, other: object) -> Any:
        if other.__class__ is self.__class__:
            return key(self) == key(other)
        return NotImplemented

    def __hash__(self: Any) -> int:
        return hash(key(self))

    return __eq__, __hash__


def __setattr__(self: Any, name: str, value: object) -> None:
    """Assignment to a record's field fails, as on a frozen dataclass."""
    raise FrozenInstanceError(f"cannot assign to field {name!r}")


def __delattr__(self: Any, name: str) -> None:
    """Deletion of a record's field fails, as on a frozen dataclass."""
    raise FrozenInstanceError(f"cannot delete field {name!r}")


def __getstate__(self: Any) -> list[Any]:
    """The fields' values, for pickling and copying (as a frozen dataclass's)."""
    return [getattr(self, f.name) for f in dataclasses.fields(self)]


def __setstate__(self: Any, state: list[Any]) -> None:
    """Fill the fields from `__getstate__`'s values."""
    for f, value in zip(dataclasses.fields(self), state, strict=True):
        object.__setattr__(self, f.name, value)


def _order(names: tuple[str, ...]) -> dict[str, Callable[..., Any]]:
    """``__lt__``, ``__le__``, ``__gt__`` and ``__ge__`` over `names`' values."""
    key = _key(names)

    def compare(test: Callable[[Any, Any], bool], name: str) -> Callable[..., Any]:
        def method(self: Any, other: object) -> Any:
            if other.__class__ is self.__class__:
                return test(key(self), key(other))
            return NotImplemented

        method.__name__ = name
        return method

    tests = {"__lt__": operator.lt, "__le__": operator.le}
    tests |= {"__gt__": operator.gt, "__ge__": operator.ge}
    return {name: compare(test, name) for name, test in tests.items()}


def _own(cls: type, order: bool) -> set[str]:
    """The methods `cls`'s body defines, which `record` keeps (as `dataclass`)."""
    body = cls.__dict__
    own = {name for name in ("__init__", "__repr__", "__eq__") if name in body}
    if body.get("__hash__") is not None or "__hash__" in body and "__eq__" not in body:
        own.add("__hash__")
    refused = ["__setattr__", "__delattr__"]
    refused += ["__lt__", "__le__", "__gt__", "__ge__"] if order else []
    if any(name in body for name in refused):
        raise TypeError(f"record {cls.__qualname__} defines one of {refused}")
    return own


def _methods(made: type, eq: bool, order: bool) -> dict[str, Callable[..., Any]]:
    """The methods `record` gives the dataclass `made`."""
    known = dataclasses.fields(made)
    compared = tuple(f.name for f in known if f.compare)
    methods: dict[str, Callable[..., Any]] = {
        "__init__": _init(made),
        "__repr__": _repr(tuple(f.name for f in known if f.repr)),
    }
    if eq:
        methods["__eq__"], methods["__hash__"] = _compare(compared)
    return methods | (_order(compared) if order else {})


def _make(cls: T, kw_only: bool, eq: bool, order: bool) -> T:
    """`cls` as a record (see the module's docstring)."""
    if order and not eq:
        raise ValueError("eq must be true if order is true")
    own = _own(cls, order)
    if cls.__doc__ is None:  # dataclass would ask inspect, which compiles regexes
        cls.__doc__ = f"{cls.__name__}({', '.join(cls.__annotations__)})"
    made = cast(
        T,
        dataclasses.dataclass(
            cls, init=False, repr=False, eq=False, slots=True, kw_only=kw_only
        ),
    )
    for name, method in _methods(made, eq, order).items():
        if name not in own:
            method.__qualname__ = f"{made.__qualname__}.{name}"
            type.__setattr__(made, name, method)
    for shared in (__setattr__, __delattr__, __getstate__, __setstate__):
        type.__setattr__(made, shared.__name__, shared)
    return made


@overload
def record(cls: T, /) -> T: ...


@overload
def record(
    *, kw_only: bool = False, eq: bool = True, order: bool = False
) -> Callable[[T], T]: ...


@dataclass_transform(frozen_default=True, field_specifiers=(dataclasses.field,))
def record(
    cls: T | None = None,
    /,
    *,
    kw_only: bool = False,
    eq: bool = True,
    order: bool = False,
) -> T | Callable[[T], T]:
    """``@dataclass(frozen=True, slots=True, ...)``, its methods not compiled."""
    if cls is not None:
        return _make(cls, kw_only, eq, order)
    return lambda late: _make(late, kw_only, eq, order)
