"""Labels placed off each other: a few candidate spots, the first that is free.

Matplotlib places an annotation where it is told, so two sensors dropped
side by side, or a sensor under the robot's disc, get labels drawn over
each other and over the discs (issue 24, ``selection-compare.png``).
`place_labels` moves each movable label, in order, to the first of
`SENSOR_OFFSETS` where its box overlaps nothing already there: the other
texts of the axes (objects' labels, numbered motion-plan starts), the
labels placed before it, and the discs of the axes (the outline of an
unfilled one, the whole of a filled one). Where no spot is free, it takes
the one that overlaps least. Positions are measured after a layout pass,
in display units, so they hold at any resolution.

Entry point: `place_labels`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Circle
from matplotlib.text import Annotation
from matplotlib.transforms import Bbox

SENSOR_OFFSETS: tuple[tuple[float, float], ...] = (
    (5, -9),
    (6, 4),
    (-14, -9),
    (-14, 4),
    (12, -18),
    (12, 12),
    (-22, -18),
    (-22, 12),
    (-4, 16),
    (-4, -24),
    (22, -4),
    (-32, -4),
)
"""Where a label may go, in points from its point: the first is preferred."""

PAD = 1.5
"""Space kept around a text's box, in pixels."""


def place_labels(figure: Figure, ax: Axes, movable: Sequence[Annotation]) -> None:
    """Move each of `movable` to its first free spot (see the module)."""
    if not movable:
        return
    figure.draw_without_rendering()  # the layout, so positions are final
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    ours = set(map(id, movable))
    boxes = [
        _padded(text.get_window_extent(renderer))
        for text in ax.texts
        if id(text) not in ours and text.get_visible() and text.get_text()
    ]
    discs = [_disc(ax, patch) for patch in ax.patches if isinstance(patch, Circle)]
    for label in movable:
        best: tuple[float, tuple[float, float]] | None = None
        for offset in SENSOR_OFFSETS:
            label.xyann = offset
            box = _padded(label.get_window_extent(renderer))
            cost = sum(_overlap(box, other) for other in boxes)
            cost += sum(_disc_cost(box, disc) for disc in discs)
            if best is None or cost < best[0]:
                best = (cost, offset)
            if cost == 0.0:
                break
        assert best is not None
        label.xyann = best[1]
        boxes.append(_padded(label.get_window_extent(renderer)))


Disc = tuple[float, float, float, bool]
"""A circle in display units: centre x and y, radius, and whether it is filled."""


def _disc(ax: Axes, patch: Circle) -> Disc:
    cx, cy = ax.transData.transform(patch.center)
    edge_x, _ = ax.transData.transform(
        (patch.center[0] + patch.radius, patch.center[1])
    )
    return float(cx), float(cy), float(abs(edge_x - cx)), bool(patch.get_fill())


def _padded(box: Bbox) -> Bbox:
    return Bbox.from_extents(box.x0 - PAD, box.y0 - PAD, box.x1 + PAD, box.y1 + PAD)


def _overlap(a: Bbox, b: Bbox) -> float:
    """The area two boxes share."""
    width = min(a.x1, b.x1) - max(a.x0, b.x0)
    height = min(a.y1, b.y1) - max(a.y0, b.y0)
    return width * height if width > 0 and height > 0 else 0.0


def _disc_cost(box: Bbox, disc: Disc) -> float:
    """How much `box` covers `disc`: its outline, or any of it when filled.

    The cost is the box's area when it touches what counts, so that a
    label over a disc weighs as much as one over another label.
    """
    cx, cy, radius, filled = disc
    near = math.hypot(
        max(box.x0 - cx, 0.0, cx - box.x1), max(box.y0 - cy, 0.0, cy - box.y1)
    )
    far = max(
        math.hypot(x - cx, y - cy) for x in (box.x0, box.x1) for y in (box.y0, box.y1)
    )
    touches = near <= radius and (filled or far >= radius)
    return box.width * box.height if touches else 0.0
