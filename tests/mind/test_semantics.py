"""Each rule of the architecture: its function and its emitted text agree.

`pugu.mind.semantics` defines every rule once, as a Python function for the
reference engines and as the text the fast tier's generators write. Here
each text is compiled as the generators compile it (no builtins, the
generated names it uses in its namespace) and evaluated on a grid of
values, including ``-0.0``, huge and tiny numbers, ints, bools and symbols;
it must give what the function gives (compared by ``repr``, so ``-0.0``
differs from ``0.0``), or fail where the function fails.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from typing import Any

import pytest

from pugu.fast.loopruntime import NAMES
from pugu.mind import semantics

NUMBERS: list[Any] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    0.99,
    1.0 - 1e-16,
    1e-300,
    -1e-300,
    5e-324,
    1e-12,
    -1e-12,
    9.99e-13,
    1.7e308,
    -1.7e308,
    math.inf,
    -math.inf,
    2,
    0,
    True,
    False,
]
VALUES: list[Any] = [*NUMBERS, "red", "blue", ""]


def emitted(text: str, **fields: str) -> Callable[..., Any]:
    """The rule's text as a function of `fields`, compiled as generated code is."""
    names = list(fields)
    body = text.format(**{name: f"_a{i}" for i, name in enumerate(names)})
    source = f"def _f({', '.join(f'_a{i}' for i in range(len(names)))}):\n"
    source += f"    return {body}\n"
    scope: dict[str, Any] = {"__builtins__": {}, **NAMES}
    exec(compile(source, "<test>", "exec"), scope)
    function: Callable[..., Any] = scope["_f"]
    return function


def outcome(function: Callable[..., Any], *args: Any) -> str:
    try:
        return repr(function(*args))
    except (ArithmeticError, TypeError, ValueError) as error:
        return type(error).__name__


CASES = [
    ("satisfied", semantics.SATISFIED, ("veracity", "threshold"), NUMBERS),
    ("negated", semantics.NEGATED, ("veracity",), NUMBERS),
    ("mismatch", semantics.MISMATCH, ("veracity",), NUMBERS),
    ("replaces", semantics.REPLACES, ("new", "old"), NUMBERS),
    ("added", semantics.ADDED, ("old", "value"), VALUES),
    ("still", semantics.STILL_TEXT, ("change",), NUMBERS),
]


@pytest.mark.parametrize(("name", "text", "fields", "grid"), CASES)
def test_a_rule_and_its_text_agree(
    name: str, text: str, fields: tuple[str, ...], grid: list[Any]
) -> None:
    function = getattr(semantics, name)
    generated = emitted(text, **{f: f for f in fields})
    for args in itertools.product(grid, repeat=len(fields)):
        assert outcome(generated, *args) == outcome(function, *args), (name, args)


def test_clamped_and_its_text_agree_on_finite_veracities() -> None:
    # Veracities are checked finite before they are clamped (NaN is an error).
    generated = emitted(semantics.CLAMPED, veracity="veracity")
    for value in NUMBERS:
        if isinstance(value, float) and not math.isfinite(value):
            continue
        assert outcome(generated, value) == outcome(semantics.clamped, value), value


def test_capped_and_its_two_steps_agree() -> None:
    low = emitted(semantics.CAPPED_LOW, value="value", low="low")
    high = emitted(semantics.CAPPED_HIGH, value="value", high="high")
    for value, lo, hi in itertools.product(NUMBERS, repeat=3):
        if lo > hi:
            continue  # the checker refuses such a cap range
        expected = outcome(semantics.capped, value, lo, hi)
        assert outcome(_steps, low, high, value, lo, hi) == expected


def _steps(low: Any, high: Any, value: Any, lo: Any, hi: Any) -> Any:
    return high(low(value, lo), hi)


def test_capped_is_the_clamp_the_paper_describes() -> None:
    for value, lo, hi in itertools.product(NUMBERS, repeat=3):
        if lo <= hi and not (isinstance(value, float) and math.isnan(value)):
            assert semantics.capped(value, lo, hi) == min(hi, max(lo, value))


def test_same_value_and_its_float_text_agree_on_floats() -> None:
    generated = emitted(semantics.SAME_FLOAT, old="old", new="new")
    floats = [v for v in NUMBERS if type(v) is float]
    for old, new in itertools.product(floats, repeat=2):
        assert outcome(generated, old, new) == outcome(semantics.same_value, old, new)


def test_same_value_tells_types_signs_and_symbols_apart() -> None:
    same = semantics.same_value
    assert same(0.0, 0.0) and same(-0.0, -0.0) and same("red", "red")
    assert not same(0.0, -0.0) and not same(1, 1.0) and not same(True, 1)
    assert not same("red", "blue") and same(2, 2)


def test_held_and_its_text_agree() -> None:
    generated = emitted(semantics.HELD, row="row")
    rows: list[Any] = [None, ("p", ("a",), 0.5), ("p", (), -0.0), ("p", (), 1.0)]
    for row in rows:
        assert outcome(generated, row) == outcome(semantics.held, row)
    assert semantics.held(None) == 0.0


def test_still_is_the_no_change_tolerance() -> None:
    assert semantics.still(9.99e-13) and semantics.still(-9.99e-13)
    assert not semantics.still(1e-12) and not semantics.still(math.inf)
    assert semantics.still(0.0) and semantics.still(-0.0)
