"""What a PID skill's intention remembers from one cycle to the next.

A skill with ``:integral`` or ``:derivative`` gains (docs/language.md, "PID
control") needs, besides its target's mismatch now, its mismatch on the
previous cycle and, per attribute with an integral gain, the integral so
far. `PidMemory` holds that for one intention; a `pugu.mind.state.State`
carries the memory of the intentions that applied on the cycle that made
it (none for a start state or a perceived one), so a trajectory stays a
pure function of its start and intentions, and the states that share
simulations (`pugu.simulation.shared_with`) carry what they need. An
intention that did not apply on the previous cycle starts afresh: integral
0, no previous mismatch. `PidTerms` is what an applying intention computed
on a cycle, kept on its `pugu.mind.steps.ActiveIntention` until the cap
decides its new integral (`pugu.pid.remembered`).
"""

from __future__ import annotations

from typing import NamedTuple

from pugu.mind.intentions import Intention

Slot = tuple[str, str, str]
"""An entity attribute, ``(type, id, attribute)`` (`pugu.mind.state.EntityAttr`)."""


class PidMemory(NamedTuple):
    """One intention's PID memory after a cycle it applied on."""

    intention: Intention
    mismatch: float
    """Its mismatch on that cycle (the next cycle's previous mismatch)."""
    integrals: tuple[tuple[Slot, float], ...]
    """Its integral for each attribute with an integral gain."""


Memory = tuple[PidMemory, ...]
"""The PID memory of the intentions that applied on a cycle, in their order."""


class PidTerms(NamedTuple):
    """An applying PID intention's integrals on one cycle, before the cap."""

    integrals: tuple[tuple[Slot, float, float], ...]
    """``(attribute, integral before the cycle, growth this cycle)``."""


def recalled(memory: Memory, intention: Intention) -> PidMemory | None:
    """`intention`'s memory, or None when it did not apply on the last cycle."""
    for kept in memory:
        if kept.intention == intention:
            return kept
    return None
