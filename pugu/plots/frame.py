"""What every picture of pugu shares: the figure, the world-frame axes, legends.

A figure on the Agg canvas (no display, no pyplot) sized so that a scene's
axes keep an equal aspect, the axes of a world frame, the circle that stands
for a disc in a legend, and the dotted lines where motion plans start.
"""

from __future__ import annotations

from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle

AXES_WIDTH = 5.2
AXES_HEIGHT = 5.6
"""The largest axes, in inches; the scene is scaled to fit at equal aspect."""


def new_figure(
    width: float, height: float, dpi: float = 100.0, constrained: bool = True
) -> Figure:
    """A figure on the Agg canvas (no display, no pyplot)."""
    figure = Figure(
        figsize=(width, height), dpi=dpi, layout="constrained" if constrained else None
    )
    FigureCanvasAgg(figure)
    return figure


def frame_axes(ax: Axes, bounds: Sequence[float], units: str) -> None:
    """An equal-aspect world frame over `bounds` (x0, x1, y0, y1), in `units`."""
    ax.set_xlim(bounds[0], bounds[1])
    ax.set_ylim(bounds[2], bounds[3])
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel(f"x ({units})")
    ax.set_ylabel(f"y ({units})")
    ax.grid(True, color="#e5e7e9", linewidth=0.6)
    ax.set_axisbelow(True)


def legend_circle(
    legend: object,
    orig_handle: object,
    xdescent: float,
    ydescent: float,
    width: float,
    height: float,
    fontsize: float,
) -> Circle:
    """A disc's legend symbol: a circle in the middle of the handle's box."""
    del legend, orig_handle, fontsize
    return Circle((width / 2 - xdescent, height / 2 - ydescent), 0.7 * height)


def figure_size(
    bounds: tuple[float, float, float, float], rows: int
) -> tuple[float, float]:
    """A figure size whose axes fit the scene at equal aspect, in inches.

    `rows` is the number of legend rows under the axes; 3.6 inches of width
    are kept for the y label and the legend on the right.
    """
    span_x, span_y = bounds[1] - bounds[0], bounds[3] - bounds[2]
    scale = min(AXES_WIDTH / span_x, AXES_HEIGHT / span_y)
    width = max(6.5, span_x * scale + 3.6)
    return width, span_y * scale + 1.1 + 0.2 * rows


def mark_motion_plans(axes: Sequence[Axes], lengths: Sequence[int]) -> None:
    """A dotted line where each motion plan starts, numbered on the top axes.

    `lengths` are the motion plans' numbers of steps, in execution order.
    """
    start = 0
    for number, length in enumerate(lengths, 1):
        for ax in axes:
            ax.axvline(start, color="#7f8c8d", linestyle=":", linewidth=0.9)
        axes[0].annotate(
            str(number),
            (start, 1.0),
            xycoords=("data", "axes fraction"),
            xytext=(2, 2),
            textcoords="offset points",
            fontsize="x-small",
            color="#515a5a",
        )
        start += length


def number_badge(
    ax: Axes, at: tuple[float, float], number: int, colour: str, shift: int = 0
) -> None:
    """A motion plan's number in a small circle up and left of `at`.

    `shift` moves it a further badge's width left (past earlier badges at
    the same place).
    """
    ax.annotate(
        str(number),
        at,
        xytext=(-12 - 13 * shift, 12),
        textcoords="offset points",
        ha="center",
        va="center",
        fontsize="x-small",
        color=colour,
        bbox={"boxstyle": "circle,pad=0.2", "fc": "white", "ec": colour, "lw": 1.0},
        zorder=6,
    )
