"""Plots of a results store: a metric against a parameter, a line per scenario.

`plot_png` draws, for each scenario (and each combination of the extra
grouping names), the mean of a metric over the cells at each value of the
x parameter, and returns the figure as PNG bytes. It uses matplotlib's Agg
canvas on a `Figure` of its own, never pyplot, so no global backend or
figure state is touched. matplotlib is imported only when a plot is drawn.
"""

from __future__ import annotations

import io
from collections.abc import Sequence

from pugu.sweep.report import (
    METRICS,
    ReportError,
    check_names,
    mean,
    order_key,
    value_of,
)
from pugu.sweep.store import CellRow

_STYLES = ("-", "--", ":", "-.")


def plot_png(
    rows: Sequence[CellRow], x: str, metric: str, by: Sequence[str] = ()
) -> bytes:
    """A PNG of the mean `metric` against `x`, one line per scenario and `by`."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    check_names(rows, [x, *by])
    lines = _lines(rows, x, metric, [n for n in by if n not in (x, "scenario")])
    if not lines:
        raise ReportError(
            f"nothing to plot: no cell measured {metric} (expected a metric "
            f"among {', '.join(METRICS)} that the cells have)"
        )
    figure = Figure(figsize=(9.0, 4.5), dpi=120, layout="constrained")
    FigureCanvasAgg(figure)
    axes = figure.add_subplot()
    scenarios = sorted({label[0] for label in lines})
    for (scenario, *rest), points in sorted(lines.items()):
        extra = sorted({tuple(label[1:]) for label in lines})
        axes.plot(
            [p[0] for p in points],
            [p[1] for p in points],
            marker="o",
            color=f"C{scenarios.index(scenario) % 10}",
            linestyle=_STYLES[extra.index(tuple(rest)) % len(_STYLES)],
            label=", ".join([scenario, *rest]),
        )
    axes.set_xlabel(x)
    axes.set_ylabel(f"mean {METRICS[metric]}")
    axes.set_title(f"{METRICS[metric]} against {x}")
    if metric == "success":
        axes.set_ylim(-0.05, 1.05)  # a rate: the whole range, always
    axes.grid(True, alpha=0.3)
    axes.legend(fontsize="small", loc="center left", bbox_to_anchor=(1.02, 0.5))
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", metadata={"Software": None})
    return buffer.getvalue()


def _lines(
    rows: Sequence[CellRow], x: str, metric: str, by: Sequence[str]
) -> dict[tuple[str, ...], list[tuple[float | str, float]]]:
    """For each line label, its points (x value, mean metric) in x order."""
    buckets: dict[tuple[str, ...], dict[str, list[float | None]]] = {}
    for row in rows:
        at = value_of(row, x)
        if at is None:
            continue
        label = (row.scenario, *(f"{n}={value_of(row, n)}" for n in by))
        buckets.setdefault(label, {}).setdefault(at, []).append(getattr(row, metric))
    texts = {at for by_x in buckets.values() for at in by_x}
    numeric = all(order_key(t)[0] == 0 for t in texts)
    lines: dict[tuple[str, ...], list[tuple[float | str, float]]] = {}
    for label, by_x in buckets.items():
        points = [
            (float(at) if numeric else at, value)
            for at in sorted(by_x, key=order_key)
            if (value := mean(by_x[at])) is not None
        ]
        if points:
            lines[label] = points
    return lines
