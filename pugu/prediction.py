"""Predicting the next state (paper 4.3) as a mental simulation does it, fast.

`predict` gives what state processing (`pugu.processing`) gives for one
cycle: the capped controls written, the summed process changes, and the
next percept set. It works on percept rows: a table is copied only for an
entity whose values change, the records of unchanged entities are shared,
and it notes which types and attributes changed so that inference can reuse
what does not depend on them (`pugu.inference`). Anything unusual (an
undeclared control, a process left to the reference matcher, a change that
names an unknown entity or a non-numeric attribute, a sum that is not
finite, generated code that fails) takes the general path of
`pugu.processing`, which reports errors where they arise.

Entry points: `predict`, and `on_rows` (its fast path alone).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from pugu.faults import check_changes
from pugu.lang.syntax import Value
from pugu.mind.beliefs import same_value
from pugu.mind.state import Changes, EntityAttr, Percepts, Row, State
from pugu.processing import Processing, apply_changes

STILL = 1e-12
"""Deltas below this in absolute value count as no change."""


Tables = dict[tuple[str, str], dict[str, Value]]
"""New attribute tables by ``(type, id)``, not yet in a percept set."""


@dataclass(frozen=True, slots=True)
class Prediction:
    """One cycle's state processing.

    `percepts` is None when nothing changes (every delta below `STILL`);
    `changes` says what differs from the state's percepts (None: not known).
    """

    written: dict[EntityAttr, float]
    deltas: dict[EntityAttr, float]
    percepts: Percepts | None
    changes: Changes | None


def predict(
    processing: Processing, state: State, sums: Mapping[EntityAttr, float]
) -> Prediction:
    """Write the capped controls, run the processes and add their changes."""
    try:
        found = on_rows(processing, state, sums)
    except Exception:  # the general path reports what went wrong
        found = None
    return found if found is not None else _general(processing, state, sums)


def _general(
    processing: Processing, state: State, sums: Mapping[EntityAttr, float]
) -> Prediction:
    percepts, written = processing.write(state.percepts, sums)
    deltas = processing.changes(percepts, state)
    if _still(deltas):
        return Prediction(written, deltas, None, None)
    check_changes(processing.problem, percepts, state, deltas)
    return Prediction(written, deltas, apply_changes(percepts, deltas), None)


def _still(deltas: Mapping[EntityAttr, float]) -> bool:
    return all(map(STILL.__gt__, map(abs, deltas.values())))


def on_rows(
    processing: Processing, state: State, sums: Mapping[EntityAttr, float]
) -> Prediction | None:
    """`predict` on percept rows; None (or an exception) where the general path must.

    Written as few calls as the work allows: it runs on every simulated step.
    """
    percepts = state.percepts
    kinds: set[str] = set()
    attributes: set[tuple[str, str]] = set()
    fresh: Tables = {}
    rows = dict(percepts.rows)
    written = _written(processing, rows, sums, fresh, kinds, attributes)
    if written is None:
        return None
    tables = dict(percepts.tables)
    tables.update(fresh)
    beliefs = state.beliefs
    deltas: dict[EntityAttr, float] = {}
    processes = processing.problem.kb.fused.processes.get()
    if processes is None:
        return None
    processes(
        rows.get,
        tables.get,
        beliefs.tables.get,
        processing.problem.settings.satisfaction_threshold,
        deltas,
        deltas.get,
    )
    if _still(deltas):
        return Prediction(written, deltas, None, None)
    copied = _added(deltas, tables, fresh, attributes)
    if copied is None:
        return None
    pick = tables.get
    for kind in copied:
        rows[kind] = tuple([(ident, pick((kind, ident))) for ident, _ in rows[kind]])  # type: ignore[misc]
    return Prediction(written, deltas, Percepts(rows, tables), (kinds, attributes))


def _written(
    processing: Processing,
    rows: dict[str, tuple[Row, ...]],
    sums: Mapping[EntityAttr, float],
    fresh: Tables,
    kinds: set[str],
    attributes: set[tuple[str, str]],
) -> dict[EntityAttr, float] | None:
    """The capped controls, written into copies of the rows that change.

    Each copied table goes into `fresh` and `rows`. None when a value is
    for an undeclared control.
    """
    written: dict[EntityAttr, float] = {}
    for kind, specs in processing.caps:
        group = rows.get(kind)
        if not group:
            continue
        made: list[Row] | None = None
        for position, (ident, table) in enumerate(group):
            copy: dict[str, Value] | None = None
            for attr, low, high in specs:
                key = (kind, ident, attr)
                value = sums.get(key, 0.0)
                value = value if value > low else low  # max(low, value)
                value = written[key] = value if value < high else high  # min(high, ..)
                old = table.get(attr)
                if old is not None and same_value(old, value):
                    continue
                if copy is None:
                    copy = fresh[(kind, ident)] = dict(table)
                copy[attr] = value
                attributes.add((kind, attr))
                if old is None:
                    kinds.add(kind)  # a new attribute name
            if copy is not None:
                made = list(group) if made is None else made
                made[position] = (ident, copy)
        if made is not None:
            rows[kind] = tuple(made)
    if any(key not in written for key in sums):
        return None  # an undeclared control or an unknown entity
    return written


def _added(
    deltas: Mapping[EntityAttr, float],
    tables: dict[tuple[str, str], Mapping[str, Value]],
    fresh: Tables,
    attributes: set[tuple[str, str]],
) -> set[str] | None:
    """Add `deltas` into `tables`; the types whose rows need new tables, or None.

    None where the general path must: a delta names an unknown entity or a
    missing or non-float attribute, or a sum is not finite. The tables in
    `fresh` (the controls written) are changed in place: nothing outside
    this prediction has them. Any other table that changes is copied first.
    """
    copied: set[str] = set()
    for (kind, ident, attr), delta in deltas.items():
        entity = (kind, ident)
        table = fresh.get(entity)
        found = tables.get(entity) if table is None else table
        if found is None:
            return None
        old = found.get(attr)
        if type(old) is not float or type(delta) is not float:
            return None
        total = old + delta
        if total - total != 0.0:
            return None
        if same_value(old, total):
            continue
        if table is None:
            table = fresh[entity] = dict(found)
            tables[entity] = table
            copied.add(kind)
        table[attr] = total
        attributes.add((kind, attr))
    return copied
