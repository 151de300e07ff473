"""PID control (issue 20): a skill's integral and derivative terms, and its memory.

A skill's ``:control`` gives its proportional values (paper 4.3); its
``:integral`` and ``:derivative`` clauses give gains for some of the same
entity attributes (docs/language.md, "PID control"). On a cycle an
intention of such a skill applies, with mismatch ``e``:

* each integral gain ``Ki`` (an expression, evaluated in the match like the
  control) makes the intention's integral for that attribute grow by
  ``Ki * e`` (`pugu.mind.semantics.grown`);
* each derivative gain ``Kd`` multiplies the change of the mismatch since
  the previous cycle (`changed`: 0 on the first cycle it applies);
* the control value is ``P + integral + Kd * change`` (`pid_control`).

After every intention's values are summed, `remembered` keeps each PID
intention's new integral: grown, unless the summed control of that
attribute lies beyond its cap on the side the growth pushes it (anti-windup,
`integrated`). The memory travels in the next `State`; an intention that
did not apply on a cycle starts again from nothing, and so does every
intention at the start of a simulation, of an executed motion plan and
after replanning.

This is the reference; the fast tier declines PID skills.

Entry points: `pid_values`, `remembered`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping

from pugu.mind.pid import Memory, PidMemory, PidTerms, Slot
from pugu.mind.semantics import added, changed, grown, integrated, pid_control
from pugu.mind.steps import ActiveIntention, Caps

Values = tuple[tuple[Slot, float], ...]
"""Control values by entity attribute, in the order of the clauses."""


def pid_values(
    proportional: Values,
    integral: Iterable[tuple[Slot, float]],
    derivative: Iterable[tuple[Slot, float]],
    mismatch: float,
    memory: PidMemory | None,
) -> tuple[Values, PidTerms]:
    """An applying intention's control values with its I and D terms added.

    `integral` and `derivative` are its gains, evaluated in this cycle's
    match; `memory` is what it kept from the previous cycle (None when it
    did not apply then). Each attribute's I and D terms are added to its
    first proportional value.
    """
    before = {} if memory is None else dict(memory.integrals)
    change = changed(mismatch, None if memory is None else memory.mismatch)
    growth: dict[Slot, float] = {}
    for slot, gain in integral:
        growth[slot] = added(growth.get(slot, 0.0), grown(gain, mismatch))
    damping: dict[Slot, float] = {}
    for slot, gain in derivative:
        damping[slot] = added(damping.get(slot, 0.0), gain)
    values: list[tuple[Slot, float]] = []
    done: set[Slot] = set()
    for slot, value in proportional:
        if slot not in done:
            done.add(slot)
            kept = before.get(slot, 0.0)
            now = added(kept, growth[slot]) if slot in growth else kept
            value = pid_control(value, now, damping.get(slot, 0.0), change)
        values.append((slot, value))
    terms = tuple((slot, before.get(slot, 0.0), g) for slot, g in growth.items())
    return tuple(values), PidTerms(terms)


def remembered(
    active: Iterable[ActiveIntention], sums: Mapping[Slot, float], caps: Caps
) -> Memory:
    """The PID memory after a cycle: each applying PID intention's integrals.

    `sums` are the summed controls before the cap; an integral does not
    grow while its attribute's sum is beyond the cap it grows toward.
    """
    pid = [(applied, applied.pid) for applied in active if applied.pid is not None]
    if not pid:  # no PID skill applied: nothing to remember, nothing to look up
        return ()
    ranges = {(k, attr): (low, high) for k, specs in caps for attr, low, high in specs}
    memory: list[PidMemory] = []
    for applied, terms in pid:
        integrals = tuple(
            (slot, integrated(old, growth, sums.get(slot, 0.0), *_range(ranges, slot)))
            for slot, old, growth in terms.integrals
        )
        memory.append(PidMemory(applied.intention, applied.mismatch, integrals))
    return tuple(memory)


def _range(
    ranges: Mapping[tuple[str, str], tuple[float, float]], slot: Slot
) -> tuple[float, float]:
    """The cap range of an attribute; an undeclared control has none."""
    kind, _, attr = slot
    return ranges.get((kind, attr), (-math.inf, math.inf))
