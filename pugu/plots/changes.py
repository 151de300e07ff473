"""What a time series shows of the state: every numeric attribute that changes.

`state_rows` looks at the percepts of every simulated step and keeps each
numeric attribute (of any entity, in any domain) whose value is not the
same at every step, leaving out control attributes, which have rows of
their own. The rows are grouped by entity: one row per entity and attribute,
the entities in type and id order. A run in which more than `MAX_ROWS`
entity attributes change (a large scene) is drawn one row per type and
attribute instead, with one line per entity, and past `MAX_ROWS` of those
the rest are counted in `StateRows.left_out` rather than drawn. No
matplotlib here; `pugu.plots.series` draws the rows.

Entry point: `state_rows`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from pugu.processing import EntityAttr
from pugu.simulation import Step

MAX_ROWS = 12
"""Most rows of state attributes in one picture."""


@dataclass(frozen=True, slots=True)
class Line:
    """One attribute of one entity, step by step (NaN where it is absent)."""

    label: str
    values: tuple[float, ...]


@dataclass(frozen=True, slots=True)
class StateRow:
    """One row of the picture: its y label and its lines."""

    label: str
    lines: tuple[Line, ...]


@dataclass(frozen=True, slots=True)
class StateRows:
    """The rows to draw, whether they are by entity, and how many were left out."""

    rows: tuple[StateRow, ...]
    by_entity: bool
    left_out: int = 0


def state_rows(steps: Sequence[Step], controls: Sequence[EntityAttr]) -> StateRows:
    """The rows of the numeric attributes that change along `steps`."""
    series = _series(steps, frozenset(controls))
    if len(series) <= MAX_ROWS:
        rows = tuple(
            StateRow(f"{ident} ^{attr}", (Line(f"{ident} ^{attr}", values),))
            for (_, ident, attr), values in series.items()
        )
        return StateRows(rows, by_entity=True)
    grouped: dict[tuple[str, str], list[Line]] = {}
    for (kind, ident, attr), values in series.items():
        grouped.setdefault((kind, attr), []).append(Line(ident, values))
    rows = tuple(
        StateRow(f"{kind} ^{attr}", tuple(lines))
        for (kind, attr), lines in sorted(grouped.items())
    )
    return StateRows(rows[:MAX_ROWS], by_entity=False, left_out=len(rows[MAX_ROWS:]))


def _series(
    steps: Sequence[Step], controls: frozenset[EntityAttr]
) -> dict[EntityAttr, tuple[float, ...]]:
    """Each changing numeric attribute's values, sorted by type, id, attribute."""
    keys: set[EntityAttr] = set()
    for step in steps:
        for percept in step.state.percepts.items:
            for name, value in percept.attrs:
                if _number(value) is not None:
                    keys.add((percept.kind, percept.ident, name))
    out: dict[EntityAttr, tuple[float, ...]] = {}
    for key in sorted(keys - controls):
        values = tuple(_value(step, key) for step in steps)
        if _changes(values):
            out[key] = values
    return out


def _value(step: Step, key: EntityAttr) -> float:
    percept = step.state.percepts.get(key[0], key[1])
    number = _number(percept.attr(key[2])) if percept is not None else None
    return math.nan if number is None else number


def _number(value: object) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        return None
    return float(value)


def _changes(values: tuple[float, ...]) -> bool:
    """More than one value, or a value that appears or disappears."""
    present = {v for v in values if not math.isnan(v)}
    return len(present) > 1 or (bool(present) and any(math.isnan(v) for v in values))
