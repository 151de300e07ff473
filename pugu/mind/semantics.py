"""The rules of the architecture, each defined once: a function and the text it emits.

Every engine that applies one of these rules calls the function; every code
generator of the fast tier (`pugu.fast`) writes the text beside it, a
Python expression with named fields (``str.format``), so that generated
code computes what the function computes, value for value
(tests/mind/test_semantics.py compares each pair on a grid of values,
``-0.0``, huge and tiny ones, ints, bools and symbols among them).
Changing a rule is one edit here (docs/architecture.md, "Changing a rule of
the architecture").

The rules (paper 3.1, 4.3, 4.4):

* `held`: the veracity of a belief row, 0 for a belief not inferred;
* `satisfied`: a belief holds when its veracity reaches the threshold;
* `negated`: the veracity of ``(not X)`` is one minus that of X;
* `mismatch`: a skill's ``$MISMATCH`` is one minus its target's veracity;
* `clamped`: a veracity is clamped to [0, 1];
* `replaces`: of two beliefs with one key, a strictly higher veracity wins
  (on a tie the earlier rule's stays);
* `capped`: a control's summed value is clamped to its cap range, low then
  high;
* `added`: values for one entity attribute add up (controls over
  intentions, changes over processes, a change onto its attribute);
* `still`: a change smaller than `STILL` in size is no change;
* `same_value`: two values are the same when equal, of one type, and zeros
  of one sign;
* `grown`, `integrated`, `changed`, `pid_control`: a skill's PID terms
  (docs/language.md, "PID control"): the integral grows by gain times
  mismatch each cycle unless the summed control it drives is capped in the
  direction it grows (anti-windup), the derivative is the change of the
  mismatch since the previous cycle (0 on the first), and the control is
  the proportional value plus the integral plus derivative gain times
  change. The fast tier writes no code for PID skills (it declines them,
  `pugu.fast.compiled`), so these four have no text.
"""

from __future__ import annotations

import math
from typing import cast

from pugu.lang.syntax import Value

STILL = 1e-12
"""Changes below this in absolute value count as no change."""


def held(row: tuple[object, ...] | None) -> float:
    """The veracity of a belief row (`pugu.mind.beliefs.BeliefRow`), or 0 if None."""
    return 0.0 if row is None else cast(float, row[2])


HELD = "0.0 if {row} is None else _bver({row})"
"""`held`, with ``_bver`` (a row's veracity) in the namespace."""


def satisfied(veracity: float, threshold: float) -> bool:
    """Whether a belief of `veracity` holds at `threshold`."""
    return veracity >= threshold


SATISFIED = "{veracity} >= {threshold}"


def negated(veracity: float) -> float:
    """The veracity of the negation of a belief of `veracity`."""
    return 1.0 - veracity


NEGATED = "1.0 - {veracity}"


def mismatch(veracity: float) -> float:
    """A skill's ``$MISMATCH`` for a target of `veracity`."""
    return 1.0 - veracity


MISMATCH = "1.0 - {veracity}"


def clamped(veracity: float) -> float:
    """A finite veracity clamped to [0, 1]."""
    return min(1.0, max(0.0, veracity))


CLAMPED = "0.0 if {veracity} <= 0.0 else 1.0 if {veracity} >= 1.0 else {veracity}"
CLAMPED_COLUMN = (
    "_where({veracity} <= 0.0, 0.0, _where({veracity} >= 1.0, 1.0, {veracity}))"
)
"""`clamped` of a column of veracities (``_where`` is ``numpy.where``)."""


def replaces(new: float, old: float) -> bool:
    """Whether a belief of veracity `new` replaces one of `old` with its key."""
    return new > old


REPLACES = "{new} > {old}"


def capped(value: float, low: float, high: float) -> float:
    """A control's summed `value` clamped to [`low`, `high`], low first."""
    value = value if value > low else low
    return value if value < high else high


CAPPED_LOW = "{value} if {value} > {low} else {low}"
CAPPED_HIGH = "{value} if {value} < {high} else {high}"
"""`capped` in two steps (the second is the value written)."""


def added(old: float, value: float) -> float:
    """Two values for one entity attribute, summed."""
    return old + value


ADDED = "{old} + {value}"


def still(change: float) -> bool:
    """Whether a change is too small to count."""
    return abs(change) < STILL


STILL_TEXT = "_STILL > _abs({change})"
"""`still`, with ``_STILL`` and ``_abs`` in the generated code's namespace."""


def same_value(a: Value, b: Value) -> bool:
    """Whether two values are the same: equal, of one type, zeros of one sign.

    ``0.0 == -0.0`` in Python, but a rule may carry either into a belief or a
    trace, so a state is only unchanged when its values are the same.
    """
    if type(a) is not type(b) or a != b:
        return False
    if isinstance(a, str) or isinstance(b, str) or a != 0.0:
        return True
    return math.copysign(1.0, a) == math.copysign(1.0, b)


SAME_FLOAT = (
    "{old} == {new} and ({new} != 0.0 or _copysign(1.0, {old}) == "
    "_copysign(1.0, {new}))"
)
"""`same_value` of two floats (the generated loop's values always are),
with ``_copysign`` in the namespace."""


def grown(gain: float, mismatch: float) -> float:
    """What an intention's integral for one attribute grows by on one cycle."""
    return gain * mismatch


def integrated(
    integral: float, growth: float, summed: float, low: float, high: float
) -> float:
    """An intention's integral after a cycle (anti-windup).

    `growth` is added unless the summed control of the attribute, `summed`
    (every intention's value, before the cap), lies beyond the cap range
    [`low`, `high`] on the side the growth pushes it: a capped control's
    integral does not grow, and may still shrink.
    """
    if (growth > 0.0 and summed > high) or (growth < 0.0 and summed < low):
        return integral
    return added(integral, growth)


def changed(mismatch: float, previous: float | None) -> float:
    """The mismatch's change since the previous cycle; 0 when it starts."""
    return 0.0 if previous is None else mismatch - previous


def pid_control(
    proportional: float, integral: float, gain: float, change: float
) -> float:
    """A PID skill's control: proportional + integral + derivative gain * change."""
    return proportional + integral + gain * change
