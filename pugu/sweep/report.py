"""Reports over a results store: cell tables, groups, JSON and CSV.

A report starts from the stored rows (`pugu.sweep.store.CellRow`). Without
grouping it lists every cell; `group_rows` groups them by any of
``scenario``, ``job``, ``seed``, ``status`` or an override name, with the
number of cells and errors and the mean of each metric over the cells that
measured it (error cells measure nothing). Rows and groups are ordered by
their values, numbers numerically, so reports are deterministic; means use
`math.fsum`, so they do not depend on the order cells finished in.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from rich.table import Table

from pugu.errors import PugError
from pugu.sweep.spec import cell_label
from pugu.sweep.store import COLUMNS, CellRow

METRICS: dict[str, str] = {
    "average_utility": "average utility",
    "success": "success rate",
    "collisions": "collisions",
    "plans": "plans",
    "steps": "steps",
    "seconds": "seconds",
}
"""Each numeric column a report averages, with its label."""

FIELDS = ("scenario", "job", "seed", "status")
"""Row fields a report may group by, besides the override names."""


class ReportError(PugError):
    """A report asked for a name the results do not have."""


@dataclass(frozen=True, slots=True, kw_only=True)
class Group:
    """Cells that share the values of the grouping names."""

    values: tuple[str | None, ...]
    cells: int
    errors: int
    means: dict[str, float | None]


def value_of(row: CellRow, name: str) -> str | None:
    """A row's value for a field or override name, as text (None if unset)."""
    if name in FIELDS:
        return str(getattr(row, name))
    return row.parameters.get(name)


def row_label(row: CellRow) -> str:
    """A row's cell in words: scenario, job, overrides and seed."""
    overrides = tuple(sorted(row.parameters.items()))
    return cell_label(row.scenario, row.job, overrides, row.seed)


def parameter_names(rows: Iterable[CellRow]) -> list[str]:
    """Every override name in the rows, sorted."""
    return sorted({name for row in rows for name in row.parameters})


def check_names(rows: Sequence[CellRow], names: Iterable[str]) -> None:
    """Raise a `ReportError` for a name that is neither a field nor an override."""
    known = [*FIELDS, *parameter_names(rows)]
    for name in names:
        if name not in known:
            raise ReportError(
                f"unknown name {name!r} in the results: expected one of "
                f"{', '.join(known)}"
            )


def order_key(value: str | None) -> tuple[int, float, str]:
    """Sort numbers numerically, then text, then unset values."""
    if value is None:
        return (2, 0.0, "")
    try:
        return (0, float(value), value)
    except ValueError:
        return (1, 0.0, value)


def sort_rows(rows: Iterable[CellRow]) -> list[CellRow]:
    """Rows by scenario, job, override values (by name) and seed."""
    rows = list(rows)
    names = parameter_names(rows)
    return sorted(
        rows,
        key=lambda r: (
            r.scenario,
            r.job,
            [order_key(r.parameters.get(n)) for n in names],
            r.seed,
        ),
    )


def mean(values: Iterable[float | None]) -> float | None:
    """The mean of the values that are not None; None when there are none."""
    present = [float(v) for v in values if v is not None]
    return math.fsum(present) / len(present) if present else None


def group_rows(rows: Sequence[CellRow], by: Sequence[str]) -> list[Group]:
    """The rows grouped by the values of `by`, in value order."""
    check_names(rows, by)
    buckets: dict[tuple[str | None, ...], list[CellRow]] = {}
    for row in rows:
        buckets.setdefault(tuple(value_of(row, n) for n in by), []).append(row)
    groups = [
        Group(
            values=values,
            cells=len(members),
            errors=sum(r.status == "error" for r in members),
            means={m: mean(getattr(r, m) for r in members) for m in METRICS},
        )
        for values, members in buckets.items()
    ]
    return sorted(groups, key=lambda g: [order_key(v) for v in g.values])


def row_json(row: CellRow) -> dict[str, Any]:
    """A row as JSON: overrides as an object, inputs as a list."""
    data = {name: getattr(row, name) for name in COLUMNS}
    data["overrides"] = row.parameters
    data["inputs"] = json.loads(row.inputs)
    return data


def group_json(group: Group, by: Sequence[str]) -> dict[str, Any]:
    """A group as JSON: its values by name, counts and means."""
    return {
        "values": dict(zip(by, group.values, strict=True)),
        "cells": group.cells,
        "errors": group.errors,
        "means": group.means,
    }


_DIGITS = {"average_utility": 4, "success": 3, "seconds": 3}
"""Decimals shown for a metric in tables (2 for the others)."""


def _number(value: float | int | None, metric: str) -> str:
    if value is None:
        return "-"
    if isinstance(value, int):
        return str(value)
    return f"{value:.{_DIGITS.get(metric, 2)}f}"


def cell_table(rows: Sequence[CellRow]) -> Table:
    """Every cell, one line each; metric columns no cell measured are left out."""
    names = parameter_names(rows)
    metrics = [m for m in METRICS if any(getattr(r, m) is not None for r in rows)]
    table = Table(title=f"{len(rows)} cells")
    columns: list[tuple[str, Callable[[CellRow], str]]] = [
        ("scenario", lambda r: r.scenario),
        ("job", lambda r: r.job),
        *((n, _getter(n)) for n in names),
        ("seed", lambda r: str(r.seed)),
        ("status", lambda r: r.status),
        *((METRICS[m], _metric_getter(m)) for m in metrics),
    ]
    for title, _ in columns:
        table.add_column(title, justify="left" if title in FIELDS else "right")
    for row in rows:
        table.add_row(*(get(row) for _, get in columns))
    return table


def _getter(name: str) -> Callable[[CellRow], str]:
    return lambda row: row.parameters.get(name, "-")


def _metric_getter(metric: str) -> Callable[[CellRow], str]:
    return lambda row: _number(getattr(row, metric), metric)


def group_table(groups: Sequence[Group], by: Sequence[str]) -> Table:
    """One line per group: its values, counts and metric means."""
    metrics = [m for m in METRICS if any(g.means[m] is not None for g in groups)]
    table = Table(title=f"cells grouped by {', '.join(by)}")
    for name in by:
        table.add_column(name)
    for title in ("cells", "errors", *(f"mean {METRICS[m]}" for m in metrics)):
        table.add_column(title, justify="right")
    for group in groups:
        table.add_row(
            *(v if v is not None else "-" for v in group.values),
            str(group.cells),
            str(group.errors),
            *(_number(group.means[m], m) for m in metrics),
        )
    return table


def csv_text(rows: Sequence[CellRow]) -> str:
    """Every row as CSV: one column per override name; unset values empty."""
    names = parameter_names(rows)
    head = ["key", "scenario", "job", "seed", *names]
    tail = [f for f in COLUMNS if f not in (*head, "overrides")]
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow([*head, *tail])
    for row in rows:
        writer.writerow(
            [
                row.key,
                row.scenario,
                row.job,
                row.seed,
                *(row.parameters.get(n, "") for n in names),
                *(_csv_value(getattr(row, f)) for f in tail),
            ]
        )
    return out.getvalue()


def _csv_value(value: object) -> str:
    return "" if value is None else str(value)
