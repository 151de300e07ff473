"""Predicting the next state (paper 4.3): one cycle of state processing.

`predict` writes the capped controls into the percepts, runs the processes
(`pugu.processing`) and adds their summed changes: the next percept set of
a mental simulation. This is the reference; a simulation the fast tier
runs predicts in its generated loop instead (`pugu.fast.loop`).

Entry point: `predict`.
"""

from __future__ import annotations

from collections.abc import Mapping

from pugu.faults import check_changes
from pugu.mind.semantics import still
from pugu.mind.state import EntityAttr, Percepts, State
from pugu.processing import Processing, apply_changes
from pugu.records import record


@record
class Prediction:
    """One cycle's state processing.

    `percepts` is None when nothing changes (every delta `still`).
    """

    written: dict[EntityAttr, float]
    deltas: dict[EntityAttr, float]
    percepts: Percepts | None


def predict(
    processing: Processing, state: State, sums: Mapping[EntityAttr, float]
) -> Prediction:
    """Write the capped controls, run the processes and add their changes."""
    percepts, written = processing.write(state.percepts, sums)
    deltas = processing.changes(percepts, state)
    if all(map(still, deltas.values())):
        return Prediction(written, deltas, None)
    check_changes(processing.problem, percepts, state, deltas)
    return Prediction(written, deltas, apply_changes(percepts, deltas))
