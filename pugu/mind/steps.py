"""The records of a simulated trajectory: steps, active intentions, utilities.

A mental simulation (paper 4.2, 4.3) yields one `Step` per cycle: the
state, the utilities its motives gave (`UtilityEvent`), the intentions that
applied with their mismatch and controls (`ActiveIntention`), and the
controls written and changes made. Both tiers of the engines make them:
the reference engines (`pugu.cycle`) and the fast tier (`pugu.fast`).
"""

from __future__ import annotations

from typing import NamedTuple

from pugu.lang.syntax import MotiveKind
from pugu.mind.beliefs import BeliefKey, key_text
from pugu.mind.intentions import Intention
from pugu.mind.pid import PidTerms
from pugu.mind.state import EntityAttr, State
from pugu.trace.events import StateSimulated

Found = tuple[float, tuple[tuple[EntityAttr, float], ...]]
"""A skill's mismatch and control values on one cycle."""

Caps = tuple[tuple[str, tuple[tuple[str, float, float], ...]], ...]
"""The control caps by entity type, sorted: ``(type, ((attr, low, high), ...))``
(`pugu.processing.Processing.caps`)."""


class UtilityEvent(NamedTuple):
    """A motive's contribution at one step of a trajectory."""

    step: int
    motive: str
    key: BeliefKey
    value: float
    kind: MotiveKind

    def to_json(self) -> dict[str, object]:
        """``{step, motive, belief, value, type}``."""
        return {
            "step": self.step,
            "motive": self.motive,
            "belief": key_text(self.key),
            "value": self.value,
            "type": self.kind.value,
        }


class ActiveIntention(NamedTuple):
    """An intention that applied on a cycle, with its mismatch and controls."""

    intention: Intention
    mismatch: float
    controls: tuple[tuple[EntityAttr, float], ...]
    pid: PidTerms | None = None
    """A PID skill's integrals before the cap (`pugu.mind.pid`); None otherwise."""


class Step(NamedTuple):
    """One simulated cycle: the state, its utilities and what the agent did."""

    index: int  # type: ignore[assignment]  # the step's number, not tuple.index
    state: State
    utilities: tuple[UtilityEvent, ...]
    active: tuple[ActiveIntention, ...]
    controls: tuple[tuple[EntityAttr, float], ...]
    changes: tuple[tuple[EntityAttr, float], ...] = ()

    def event(self, simulation: int) -> StateSimulated:
        """This step as a trace event of simulation number `simulation`."""
        return StateSimulated(
            simulation=simulation,
            step=self.index,
            beliefs=tuple(b.to_json() for b in self.state.beliefs),
            active=tuple(
                {
                    "intention": a.intention.text(),
                    "mismatch": a.mismatch,
                    "controls": [_attr_json(k, v) for k, v in a.controls],
                }
                for a in self.active
            ),
            controls=tuple(_attr_json(k, v) for k, v in self.controls),
            changes=tuple(_attr_json(k, v) for k, v in self.changes),
            utilities=tuple(e.to_json() for e in self.utilities),
        )


def _attr_json(entity_attr: EntityAttr, value: float) -> dict[str, object]:
    kind, ident, attr = entity_attr
    return {"type": kind, "id": ident, "attribute": attr, "value": value}
