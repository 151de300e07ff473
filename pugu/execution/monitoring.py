"""Monitoring: how far the perceived world is from what simulation predicted.

Each cycle execution compares the perceived percepts with the predicted ones
at the same cycle index within the current motion plan. The divergence is
the largest distance, in world units, between an entity's perceived and
predicted egocentric positions, less `BEARING` per unit of predicted
distance (so that a small heading error does not make far entities
diverge); an entity that was not predicted (a new obstacle) or one whose
``^held`` differs by more than 0.5 (a dropped sensor) diverges without
bound. A maintenance motive that fires in the world but not
in the prediction (contact with an obstacle) also counts as a divergence.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pugu.lang.syntax import MotiveKind
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.utility import UtilityEvent

TOLERANCE = 0.3
"""Default divergence tolerance in world units (15 times the default noise)."""

BEARING = math.sin(math.radians(5.0))
"""Slack per unit of distance: a 5-degree bearing error is not a divergence."""


@dataclass(frozen=True, slots=True)
class Divergence:
    """How far the world is from the prediction, and why."""

    amount: float
    reason: str
    entity: str

    def beyond(self, tolerance: float) -> bool:
        """Whether this divergence calls for replanning."""
        return self.amount > tolerance


NONE = Divergence(0.0, "", "")


def divergence(perceived: Percepts, predicted: Percepts) -> Divergence:
    """The largest divergence of any entity between the two percept sets."""
    worst = NONE
    for percept in perceived.items:
        other = predicted.get(percept.kind, percept.ident)
        if other is None:
            return Divergence(math.inf, "new entity", percept.ident)
        if abs(_number(percept, "held") - _number(other, "held")) > 0.5:
            return Divergence(math.inf, "held changed", percept.ident)
        gap = max(0.0, _gap(percept, other) - BEARING * _number(other, "distance"))
        if gap > worst.amount:
            worst = Divergence(gap, "position", percept.ident)
    return worst


def unexpected_motive(
    perceived: list[UtilityEvent], predicted: tuple[UtilityEvent, ...]
) -> Divergence | None:
    """A negative maintenance utility perceived but not predicted, if any."""
    expected = {e.key for e in predicted if e.value < 0}
    for event in perceived:
        negative = event.kind is MotiveKind.MAINTENANCE and event.value < 0
        if negative and event.key not in expected:
            return Divergence(math.inf, "maintenance motive", " ".join(event.key[1]))
    return None


def _gap(a: Percept, b: Percept) -> float:
    """The distance between two egocentric positions of one entity."""
    ax, ay = _place(a)
    bx, by = _place(b)
    return math.hypot(ax - bx, ay - by)


def _place(percept: Percept) -> tuple[float, float]:
    distance = _number(percept, "distance")
    angle = math.radians(_number(percept, "angle"))
    return distance * math.cos(angle), distance * math.sin(angle)


def _number(percept: Percept, name: str) -> float:
    value = percept.attr(name)
    return float(value) if isinstance(value, int | float) else 0.0
