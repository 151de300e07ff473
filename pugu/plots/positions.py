"""Runs placed in a world frame from declared positions, for any domain.

A knowledge or problem file may declare which attributes of a type are
world-frame coordinates, ``(positions (drone ^x ^y) (zone ^x ^y :radius
^radius))`` (docs/language.md). With such a declaration nothing has to be
reconstructed, as the rover's egocentric run is (`pugu.plots.world`): each
entity of a declared type is simply read at every simulated step. An
entity whose position changes along the run is a mover (drawn as a path);
the others are the static scene (drawn as discs, to scale when a radius
attribute is declared). No matplotlib here; `pugu.plots.positions_figure`
draws.

Entry points: `declared_positions` (the declarations of a problem's files)
and `place_positions` (a run's entities, step by step).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from pugu.kb.load import Problem
from pugu.lang.syntax import PositionDef
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.simulation import Step


def declared_positions(problem: Problem) -> dict[str, PositionDef]:
    """Each declared type's position, in load order (the first declaration wins)."""
    found: dict[str, PositionDef] = {}
    for loaded in problem.files:
        for position in loaded.document.module.positions:
            found.setdefault(position.kind, position)
    return found


@dataclass(frozen=True, slots=True, kw_only=True)
class Placed:
    """One entity of a declared type: where it is at each step of a run."""

    kind: str
    ident: str
    xs: tuple[float, ...]
    ys: tuple[float, ...]
    radius: float  # 0 when no radius is declared or given

    @property
    def moves(self) -> bool:
        """Whether the entity is somewhere else at some step."""
        points = {(x, y) for x, y in zip(self.xs, self.ys, strict=True)}
        return len(points) > 1

    @property
    def known(self) -> list[int]:
        """The steps at which the entity has a position."""
        return [
            i
            for i, (x, y) in enumerate(zip(self.xs, self.ys, strict=True))
            if not (math.isnan(x) or math.isnan(y))
        ]


@dataclass(frozen=True, slots=True, kw_only=True)
class PlacedRun:
    """A run's motion plans (labels and lengths) and its placed entities."""

    label: str
    plans: tuple[str, ...]
    lengths: tuple[int, ...]  # steps of each motion plan, in order
    entities: tuple[Placed, ...]

    @property
    def movers(self) -> tuple[Placed, ...]:
        """The entities that move along the run."""
        return tuple(e for e in self.entities if e.moves)

    @property
    def statics(self) -> tuple[Placed, ...]:
        """The entities that stay put."""
        return tuple(e for e in self.entities if not e.moves)

    def starts(self) -> list[int]:
        """The step at which each motion plan starts."""
        out, at = [], 0
        for length in self.lengths:
            out.append(at)
            at += length
        return out


Plan = tuple[str, Sequence[Step]]
"""One motion plan of a run: its label and its simulated steps."""


def place_positions(
    declared: Mapping[str, PositionDef],
    label: str,
    plans: Sequence[Plan],
    first: Percepts,
) -> PlacedRun:
    """Every entity of a declared type at every step of `plans`, in order.

    A run with no motion plan (its goals hold at the start) is the one state
    `first`.
    """
    states = [step.state.percepts for _, steps in plans for step in steps]
    states = states or [first]
    idents = sorted(
        {
            (p.kind, p.ident)
            for state in states
            for p in state.items
            if p.kind in declared
        }
    )
    entities = tuple(_placed(declared[kind], ident, states) for kind, ident in idents)
    return PlacedRun(
        label=label,
        plans=tuple(name for name, _ in plans),
        lengths=tuple(len(steps) for _, steps in plans),
        entities=tuple(e for e in entities if e.known),
    )


def _placed(position: PositionDef, ident: str, states: Sequence[Percepts]) -> Placed:
    xs: list[float] = []
    ys: list[float] = []
    radius = 0.0
    for state in states:
        percept = state.get(position.kind, ident)
        xs.append(_number(percept, position.x))
        ys.append(_number(percept, position.y))
        if position.radius is not None and radius == 0.0:
            given = _number(percept, position.radius)
            radius = 0.0 if math.isnan(given) else max(0.0, given)
    return Placed(
        kind=position.kind, ident=ident, xs=tuple(xs), ys=tuple(ys), radius=radius
    )


def _number(percept: Percept | None, name: str) -> float:
    value = percept.attr(name) if percept is not None else None
    if isinstance(value, bool) or not isinstance(value, int | float):
        return math.nan
    return float(value)
