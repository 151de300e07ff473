"""Monitoring any domain: every perceived attribute against its prediction.

The knowledge world's monitor (the rover's built-in monitor is
`pugu.execution.monitoring.divergence`). Each cycle every numeric attribute
of every perceived entity -- the control attributes aside, which are the
agent's own output -- is compared with the predicted value at the same
cycle index within the motion plan. It diverges when the two differ by more
than the attribute's tolerance: the one the scenario's ``:tolerances`` gives
it, else `SPREAD` times its perception deviation but never less than
`FLOOR` (the rover's `Options.tolerance` is not used here). An entity that
was not predicted, or one predicted but no longer perceived, diverges
without bound, and so does a symbol that changed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from pugu.execution.monitoring import Divergence
from pugu.kb.load import Problem
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.world.profile import KindAttr, Profile, scenario_of

FLOOR = 0.05
"""The smallest tolerance of an attribute, in its units."""

SPREAD = 5.0
"""How many perception deviations a perceived value may be off its prediction."""


@dataclass(frozen=True, slots=True)
class AttributeMonitor:
    """Tolerances by entity type and attribute; controls are not compared."""

    tolerances: dict[KindAttr, float] = field(default_factory=dict)
    controls: frozenset[KindAttr] = frozenset()
    floor: float = FLOOR

    @staticmethod
    def of(
        problem: Problem, profile: Profile, floor: float = FLOOR
    ) -> AttributeMonitor:
        """The tolerances `problem` declares, else derived from `profile`."""
        tolerances = {k: max(floor, SPREAD * v) for k, v in profile.perceive.items()}
        scenario = scenario_of(problem)
        for entry in scenario.tolerances if scenario is not None else ():
            tolerances[(entry.kind, entry.attr)] = entry.value
        controls = frozenset((c.kind, c.attr) for c in problem.controls)
        return AttributeMonitor(tolerances, controls, floor)

    def tolerance(self, kind: str, attr: str) -> float:
        """How far ``^attr`` of a `kind` may be from its prediction."""
        return self.tolerances.get((kind, attr), self.floor)

    def __call__(self, perceived: Percepts, predicted: Percepts) -> Divergence | None:
        """The worst divergence beyond its tolerance, or None."""
        seen = {(p.kind, p.ident) for p in perceived.items}
        for gone in predicted.items:
            if (gone.kind, gone.ident) not in seen:
                return Divergence(math.inf, "entity gone", gone.ident)
        worst: Divergence | None = None
        for percept in perceived.items:
            other = predicted.get(percept.kind, percept.ident)
            if other is None:
                return Divergence(math.inf, "new entity", percept.ident)
            found = self._entity(percept, other)
            if found is not None and (worst is None or found.amount > worst.amount):
                worst = found
        return worst

    def _entity(self, percept: Percept, other: Percept) -> Divergence | None:
        worst: Divergence | None = None
        for attr, value in percept.attrs:
            if (percept.kind, attr) in self.controls:
                continue
            expected = other.attr(attr)
            if isinstance(value, str) or isinstance(expected, str):
                if value != expected:
                    return Divergence(math.inf, f"^{attr} changed", percept.ident)
                continue
            if expected is None:
                continue
            gap = abs(float(value) - float(expected))
            if gap > self.tolerance(percept.kind, attr) and (
                worst is None or gap > worst.amount
            ):
                worst = Divergence(gap, f"^{attr}", percept.ident)
        return worst
