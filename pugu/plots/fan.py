"""The fan of sampled futures that ``pugu plot --samples`` draws under a plan."""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from pugu.plots.world import Run

COLLISION_COLOUR = "#b2182b"
"""Sampled collisions: red, beside the plan's black crosses."""

FAN_COLOUR = "#8c8c8c"
"""The colour of sampled futures (``pugu plot --samples``)."""


def draw_fan(ax: Axes, fan: Sequence[Run]) -> list[Patch | Line2D]:
    """Each sampled future as a thin path, its collisions as small crosses."""
    for run in fan:
        frames = run.frames
        ax.plot(
            [f.pose.x for f in frames],
            [f.pose.y for f in frames],
            color=FAN_COLOUR,
            linewidth=0.7,
            alpha=0.7,
            zorder=2.5,
        )
        hits = [f for f in frames if f.collisions]
        ax.plot(
            [f.pose.x for f in hits],
            [f.pose.y for f in hits],
            linestyle="none",
            marker="x",
            markersize=3,
            color=COLLISION_COLOUR,
            alpha=0.6,
            zorder=2.6,
        )
    if not fan:
        return []
    hit = sum(1 for run in fan if run.collisions)
    return [
        Line2D(
            [],
            [],
            color=FAN_COLOUR,
            linewidth=0.7,
            label=f"{len(fan)} sampled futures ({hit} with a collision)",
        )
    ]
