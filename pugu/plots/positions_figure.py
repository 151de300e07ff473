"""The world-frame picture of a domain that declares its positions.

The static entities are discs to scale (a small dot when no radius is
declared), a light fill and an edge in their type's colour, labelled with
their ids. The declared types that stay put are coloured in the order they
are declared: red, green, purple, grey, then further colours. Each entity
that moves is a path: one run is coloured by motion plan, with a numbered
circle where each motion plan starts, the mover's disc dashed at the start
and solid at the end; several runs (``--compare``) get one colour each.
Equal axes in the domain's own units.

Entry point: `draw_positions`.
"""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch

from pugu.plots.figure import (
    OBSTACLE_COLOUR,
    OTHER_COLOUR,
    PATH_COLOURS,
    SENSOR_COLOUR,
    TARGET_COLOUR,
)
from pugu.plots.frame import figure_size, frame_axes, new_figure, number_badge
from pugu.plots.positions import Placed, PlacedRun

SCENE_COLOURS = (
    OBSTACLE_COLOUR,
    TARGET_COLOUR,
    SENSOR_COLOUR,
    OTHER_COLOUR,
    "#b7950b",
    "#2e4053",
)
"""The colours of static types, in declaration order."""

Bounds = tuple[float, float, float, float]


def draw_positions(
    runs: Sequence[PlacedRun], kinds: Sequence[str], title: str
) -> Figure:
    """`runs` in the world frame; `kinds` are the declared types, in order."""
    primary = runs[0]
    bounds = _bounds(runs)
    rows = len(primary.lengths) if len(runs) == 1 else len(runs)
    figure = new_figure(*figure_size(bounds, rows))
    ax = figure.add_subplot()
    colours = _static_colours(primary.statics, kinds)
    for entity in primary.statics:
        _static(ax, entity, colours[entity.kind])
    for number, run in enumerate(runs):
        _draw_run(ax, run, number, by_plan=len(runs) == 1)
    frame_axes(ax, bounds, "world frame")
    ax.legend(
        handles=_symbols(colours, primary),
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize="small",
        frameon=False,
    )
    if any(run.movers for run in runs):
        figure.legend(loc="outside lower center", fontsize="small", frameon=False)
    ax.set_title(title, fontsize="medium")
    return figure


def _static_colours(statics: Sequence[Placed], kinds: Sequence[str]) -> dict[str, str]:
    present = {e.kind for e in statics}
    ordered = [kind for kind in kinds if kind in present]
    return {
        kind: SCENE_COLOURS[index % len(SCENE_COLOURS)]
        for index, kind in enumerate(ordered)
    }


def _static(ax: Axes, entity: Placed, colour: str) -> None:
    at = entity.known[0]
    x, y = entity.xs[at], entity.ys[at]
    if entity.radius > 0.0:
        ax.add_patch(
            Circle(
                (x, y),
                entity.radius,
                facecolor=(*_rgb(colour), 0.18),
                edgecolor=colour,
                linewidth=1.6,
                zorder=2,
            )
        )
    else:
        ax.plot(x, y, marker="o", markersize=5, color=colour, zorder=2)
    ax.annotate(
        entity.ident,
        (x, y + entity.radius),
        xytext=(0, 3),
        textcoords="offset points",
        ha="center",
        va="bottom",
        fontsize="small",
        bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.7},
        zorder=8,
    )


def _draw_run(ax: Axes, run: PlacedRun, number: int, by_plan: bool) -> None:
    starts = run.starts()
    for mover in run.movers:
        for index, (start, length) in enumerate(zip(starts, run.lengths, strict=True)):
            colour = PATH_COLOURS[(index if by_plan else number) % len(PATH_COLOURS)]
            label = None
            if mover is run.movers[0]:
                if by_plan:
                    label = f"{index + 1} {run.plans[index]}"
                elif index == 0:
                    label = run.label
            ax.plot(
                mover.xs[start : start + length],
                mover.ys[start : start + length],
                color=colour,
                linewidth=1.8,
                label=label,
                zorder=3.5 - 0.1 * number,
            )
            if by_plan and length:
                number_badge(ax, (mover.xs[start], mover.ys[start]), index + 1, colour)
        edge = "black" if by_plan else PATH_COLOURS[number % len(PATH_COLOURS)]
        _mover_discs(ax, mover, edge)


def _mover_discs(ax: Axes, mover: Placed, colour: str) -> None:
    known = mover.known
    for step, style in ((known[0], "--"), (known[-1], "-")):
        where = (mover.xs[step], mover.ys[step])
        if mover.radius > 0.0:
            ax.add_patch(
                Circle(
                    where,
                    mover.radius,
                    fill=False,
                    edgecolor=colour,
                    linestyle=style,
                    linewidth=1.2,
                    zorder=5,
                )
            )
        else:
            ax.plot(*where, marker="o", fillstyle="none", color=colour, zorder=5)
    last = known[-1]
    ax.annotate(
        mover.ident,
        (mover.xs[last], mover.ys[last]),
        xytext=(6, -10),
        textcoords="offset points",
        fontsize="x-small",
    )


def _symbols(colours: dict[str, str], run: PlacedRun) -> list[Patch | Line2D]:
    symbols: list[Patch | Line2D] = [
        Patch(facecolor=(*_rgb(colour), 0.18), edgecolor=colour, label=kind)
        for kind, colour in colours.items()
    ]
    if run.movers:
        names = ", ".join(m.ident for m in run.movers)
        symbols += [
            Line2D(
                [],
                [],
                linestyle="none",
                marker="o",
                markerfacecolor="white",
                markeredgecolor="black",
                label="motion plan starts (numbered)",
            ),
            Patch(
                fill=False, linestyle="--", edgecolor="black", label=f"{names} at start"
            ),
            Patch(fill=False, edgecolor="black", label=f"{names} at end"),
        ]
    return symbols


def _bounds(runs: Sequence[PlacedRun]) -> Bounds:
    xs: list[float] = []
    ys: list[float] = []
    for run in runs:
        for entity in run.entities:
            r = entity.radius
            for step in entity.known:
                xs += [entity.xs[step] - r, entity.xs[step] + r]
                ys += [entity.ys[step] - r, entity.ys[step] + r + 0.3]
    if not xs:
        return (-1.0, 1.0, -1.0, 1.0)
    span = max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
    margin = 0.05 * span + 0.2
    x0, x1 = min(xs) - margin, max(xs) + margin
    y0, y1 = min(ys) - margin, max(ys) + margin
    if x1 - x0 < 1.0:
        x0, x1 = x0 - 0.5, x1 + 0.5
    if y1 - y0 < 1.0:
        y0, y1 = y0 - 0.5, y1 + 0.5
    return (x0, x1, y0, y1)


def _rgb(colour: str) -> tuple[float, float, float]:
    value = int(colour.lstrip("#"), 16)
    return ((value >> 16) / 255, ((value >> 8) & 255) / 255, (value & 255) / 255)
