"""Checks of ``(positions ...)`` declarations (which attributes are positions).

E122: a type's position declared twice (in one file or across files).
W215: a position declared for a type that no rule, update or percept
mentions (a misspelt type draws nothing). W216, when a scenario is checked:
a percept of a declared type without a number at a declared attribute, so
it cannot be placed in the world-frame picture.
"""

from __future__ import annotations

from pugu.kb.check_index import Index, error, name_span, suggest, warning
from pugu.kb.diagnostics import Diagnostic
from pugu.lang.span import Span
from pugu.lang.syntax import PositionDef, ScenarioDef


def check_positions(index: Index) -> list[Diagnostic]:
    """E122 and W215 over every module, W216 over the scenario's percepts."""
    declared = [p for m in index.modules for p in m.positions]
    out = _duplicates(declared)
    out.extend(
        warning(
            "W215",
            f"position declared for type {p.kind}, which no rule, update or "
            f"percept mentions: expected a percept type"
            f"{suggest(p.kind, index.types)}",
            name_span(p.span, p.kind),
        )
        for p in declared
        if p.kind not in index.types
    )
    if index.scenario is not None:
        out.extend(_percept_values(_first_of_each(declared), index.scenario))
    return out


def _duplicates(declared: list[PositionDef]) -> list[Diagnostic]:
    seen: dict[str, Span] = {}
    out: list[Diagnostic] = []
    for position in declared:
        at = name_span(position.span, position.kind)
        first = seen.setdefault(position.kind, at)
        if first is not at:
            out.append(
                error(
                    "E122",
                    f"duplicate position of type {position.kind} (first declared "
                    f"at {first.location()}): expected one declaration per type",
                    at,
                )
            )
    return out


def _first_of_each(declared: list[PositionDef]) -> dict[str, PositionDef]:
    first: dict[str, PositionDef] = {}
    for position in declared:
        first.setdefault(position.kind, position)
    return first


def _percept_values(
    declared: dict[str, PositionDef], scenario: ScenarioDef
) -> list[Diagnostic]:
    out: list[Diagnostic] = []
    for percept in scenario.percepts:
        position = declared.get(percept.kind)
        if position is None:
            continue
        values = dict(percept.attrs)
        names = [position.x, position.y]
        names += [position.radius] if position.radius is not None else []
        for name in names:
            value = values.get(name)
            if isinstance(value, float | int) and not isinstance(value, bool):
                continue
            found = "no" if value is None else f"a symbol {value} at"
            out.append(
                warning(
                    "W216",
                    f"percept {percept.ident} has {found} ^{name}, which the "
                    f"position of type {percept.kind} declares: expected a "
                    "number, or it cannot be drawn in the world frame",
                    name_span(percept.span, percept.ident),
                )
            )
    return out
