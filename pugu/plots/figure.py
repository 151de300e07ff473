"""The trajectory picture: runs drawn in the world frame, as the paper's Figure 1.

Obstacles are solid red discs, target sites green rings with a light fill,
sensors purple discs (where they are at the end of the run, with a dot so
that a small one shows), all to scale. Each run is a path with heading
marks, which stop at the robot's end pose; a numbered circle marks where
each motion plan starts, the robot's disc (to scale) is drawn dashed at the
start and solid at the end, and every step at which the robot overlaps an
obstacle is marked with a black cross. The legend draws each symbol as the
picture does (discs as circles). One run is coloured by motion plan;
several runs (``--compare``) get one colour each. Labels of sensors are
moved off each other, off the robot's discs and off the objects' labels
(`pugu.plots.labels`).

Entry points: `draw_trajectory`, and `draw_scene` (shared with the animation).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerPatch
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Patch
from matplotlib.text import Annotation

from pugu.plots.fan import draw_fan
from pugu.plots.frame import (
    figure_size,
    frame_axes,
    legend_circle,
    new_figure,
    number_badge,
)
from pugu.plots.labels import SENSOR_OFFSETS, place_labels
from pugu.plots.world import ORIGIN, Disc, Frame, Pose, Run, World

OBSTACLE_COLOUR = "#c0392b"
OBSTACLE_EDGE = "#7b241c"
TARGET_COLOUR = "#1e8449"
SENSOR_COLOUR = "#7d3c98"
OTHER_COLOUR = "#808b96"
COLLISION_COLOUR = "#000000"
PATH_COLOURS = (
    "#1f77b4",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#7f7f7f",
    "#bcbd22",
    "#393b79",
)
"""Path colours: none of them is red, green or purple, the scene's colours."""

HEADING_MARKS = 24
"""About this many heading arrows per run."""


def draw_trajectory(
    world: World, runs: Sequence[Run], title: str, fan: Sequence[Run] = ()
) -> Figure:
    """`runs` (over a `fan` of sampled futures) in `world`: one axes, equal aspect."""
    bounds = scene_bounds(world, [*runs, *fan])
    figure = new_figure(*figure_size(bounds, _path_rows(runs)))
    ax = figure.add_subplot()
    symbols = draw_scene(ax, world, bounds)
    symbols += draw_fan(ax, fan)
    by_segment = len(runs) == 1
    starts: list[tuple[float, float]] = []  # where start labels are, to offset
    labels: list[Annotation] = []  # sensor labels, placed off the rest below
    for number, run in enumerate(runs):
        labels += _draw_run(ax, world, run, number, by_segment, starts)
    symbols += _run_symbols(runs)
    ax.legend(
        handles=symbols,
        handler_map={Circle: HandlerPatch(patch_func=legend_circle)},
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize="small",
        frameon=False,
    )
    if any(run.segments for run in runs):  # no path, no path labels
        figure.legend(loc="outside lower center", fontsize="small", frameon=False)
    ax.set_title(title, fontsize="medium")
    place_labels(figure, ax, labels)
    return figure


def draw_scene(
    ax: Axes, world: World, bounds: tuple[float, float, float, float]
) -> list[Patch | Line2D]:
    """Static discs to scale, labelled, with equal axes; the legend symbols."""
    for disc in world.statics:
        ax.add_patch(_static_patch(disc))
        ax.annotate(
            disc.ident,
            (disc.x, disc.y + disc.radius),
            xytext=(0, 3),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize="small",
            bbox={
                "boxstyle": "round,pad=0.1",
                "fc": "white",
                "ec": "none",
                "alpha": 0.7,
            },
            zorder=8,
        )
    frame_axes(ax, bounds, "world units")
    roles = {d.role for d in world.statics}
    symbols: list[Patch | Line2D] = []
    if "obstacle" in roles:
        symbols.append(_static_patch_proxy("obstacle"))
    if "target" in roles:
        symbols.append(_static_patch_proxy("target"))
    if roles - {"obstacle", "target"}:
        symbols.append(_static_patch_proxy("other"))
    return symbols


def role_colour(role: str) -> str:
    """The colour of an entity by its role (``^type``)."""
    return {"obstacle": OBSTACLE_COLOUR, "target": TARGET_COLOUR}.get(
        role, OTHER_COLOUR
    )


def _static_patch(disc: Disc) -> Circle:
    if disc.role == "obstacle":
        return Circle(
            (disc.x, disc.y),
            disc.radius,
            facecolor=OBSTACLE_COLOUR,
            edgecolor=OBSTACLE_EDGE,
            linewidth=1.0,
            zorder=2,
        )
    colour = role_colour(disc.role)
    return Circle(
        (disc.x, disc.y),
        disc.radius,
        facecolor=(*_rgb(colour), 0.18),
        edgecolor=colour,
        linewidth=1.6,
        zorder=2,
    )


def _static_patch_proxy(role: str) -> Patch:
    if role == "obstacle":
        return Patch(facecolor=OBSTACLE_COLOUR, edgecolor=OBSTACLE_EDGE, label=role)
    colour = role_colour(role)
    label = "target site" if role == "target" else "other object"
    return Patch(facecolor=(*_rgb(colour), 0.18), edgecolor=colour, label=label)


def _rgb(colour: str) -> tuple[float, float, float]:
    value = int(colour.lstrip("#"), 16)
    return ((value >> 16) / 255, ((value >> 8) & 255) / 255, (value & 255) / 255)


def _draw_run(
    ax: Axes,
    world: World,
    run: Run,
    number: int,
    by_segment: bool,
    starts: list[tuple[float, float]],
) -> list[Annotation]:
    """Draw `run`; its sensors' labels, for `place_labels` to move."""
    every = max(1, len(run.frames) // HEADING_MARKS)
    end = run.frames[-1].pose if run.frames else ORIGIN
    for index, segment in enumerate(run.segments):
        colour = PATH_COLOURS[(index if by_segment else number) % len(PATH_COLOURS)]
        frames = segment.frames
        label = f"{index + 1} {segment.label}" if by_segment else None
        if not by_segment and index == 0:
            label = _run_label(run)
        ax.plot(
            [f.pose.x for f in frames],
            [f.pose.y for f in frames],
            color=colour,
            linewidth=1.8,
            label=label,
            zorder=3.5 - 0.1 * number,  # the first run (the plan) on top
        )
        _heading_marks(ax, frames[::every] if every > 1 else frames, colour, end)
        _start_mark(ax, frames[0], index + 1, colour, starts)
    disc_colour = "black" if by_segment else PATH_COLOURS[number % len(PATH_COLOURS)]
    _robot_discs(ax, world, run, disc_colour)
    _collision_marks(ax, run)
    if not run.frames:  # a plan with no motion plan has none
        return []
    return _sensor_marks(ax, run.frames[-1])


def _run_label(run: Run) -> str:
    hits = ", ".join(run.collisions)
    outcome = f"hits {hits}" if hits else "no collision"
    return f"{run.label}: {run.states} states, utility {run.utility:g}, {outcome}"


HEADING_LENGTH = 0.22
"""A heading mark's length, in world units (shorter near the end pose)."""


def _heading_marks(ax: Axes, frames: Sequence[Frame], colour: str, end: Pose) -> None:
    """Arrows along the heading, none reaching past the robot's end pose.

    A mark closer to the end pose than its length is cut to that distance
    (so it ends at the end pose's distance); one at the end pose is left out.
    """
    marks = [(f.pose, _mark_length(f.pose, end)) for f in frames]
    marks = [(pose, length) for pose, length in marks if length > 0.02]
    if not marks:
        return
    ax.quiver(
        [pose.x for pose, _ in marks],
        [pose.y for pose, _ in marks],
        [n * math.cos(math.radians(pose.heading)) for pose, n in marks],
        [n * math.sin(math.radians(pose.heading)) for pose, n in marks],
        color=colour,
        angles="xy",
        scale_units="xy",
        scale=1.0,
        width=0.004,
        headwidth=4.5,
        headlength=5.0,
        zorder=4,
    )


def _mark_length(pose: Pose, end: Pose) -> float:
    """`HEADING_LENGTH`, or the distance to `end` when that is shorter."""
    return min(HEADING_LENGTH, math.hypot(end.x - pose.x, end.y - pose.y))


def _start_mark(
    ax: Axes,
    frame: Frame,
    number: int,
    colour: str,
    starts: list[tuple[float, float]],
) -> None:
    """A numbered circle by the start, shifted left past earlier labels there."""
    here = (frame.pose.x, frame.pose.y)
    offset = sum(1 for x, y in starts if math.hypot(x - here[0], y - here[1]) < 0.05)
    starts.append(here)
    number_badge(ax, here, number, colour, offset)


def _robot_discs(ax: Axes, world: World, run: Run, colour: str) -> None:
    frames = run.frames or (Frame(index=0, pose=ORIGIN, movers=(), collisions=()),)
    first, last = frames[0].pose, frames[-1].pose
    for pose, style in ((first, "--"), (last, "-")):
        ax.add_patch(
            Circle(
                (pose.x, pose.y),
                world.robot_radius,
                fill=False,
                edgecolor=colour,
                linestyle=style,
                linewidth=1.2,
                zorder=5,
            )
        )


def _collision_marks(ax: Axes, run: Run) -> None:
    hits = [f for f in run.frames if f.collisions]
    if not hits:
        return
    ax.plot(
        [f.pose.x for f in hits],
        [f.pose.y for f in hits],
        linestyle="none",
        marker="x",
        markersize=5,
        color=COLLISION_COLOUR,
        zorder=7,
    )


def _sensor_marks(ax: Axes, frame: Frame) -> list[Annotation]:
    """Each sensor's disc (with a dot, for a small one) and its label."""
    labels = []
    for disc in frame.movers:
        ax.add_patch(
            Circle((disc.x, disc.y), disc.radius, color=SENSOR_COLOUR, zorder=6)
        )
        ax.plot(disc.x, disc.y, marker="o", markersize=5, color=SENSOR_COLOUR, zorder=6)
        labels.append(
            ax.annotate(
                disc.ident,
                (disc.x, disc.y),
                xytext=SENSOR_OFFSETS[0],
                textcoords="offset points",
                fontsize="x-small",
                color=SENSOR_COLOUR,
                zorder=8,
            )
        )
    return labels


def _run_symbols(runs: Sequence[Run]) -> list[Patch | Line2D]:
    symbols: list[Patch | Line2D] = [
        Line2D(
            [],
            [],
            linestyle="none",
            marker="o",
            markerfacecolor="white",
            markeredgecolor="black",
            markersize=4.5,
            markeredgewidth=0.8,
            label="motion plan starts (numbered)",
        ),
        Circle(
            (0, 0),
            fill=False,
            linestyle="--",
            edgecolor="black",
            linewidth=1.2,
            label="robot at start (origin, facing +x)",
        ),
        Circle(
            (0, 0), fill=False, edgecolor="black", linewidth=1.2, label="robot at end"
        ),
    ]
    if any(f.movers for r in runs for f in r.frames[-1:]):
        symbols.append(Circle((0, 0), color=SENSOR_COLOUR, label="sensor at end"))
    if any(r.collisions for r in runs):
        symbols.append(
            Line2D(
                [],
                [],
                linestyle="none",
                marker="x",
                color=COLLISION_COLOUR,
                label="collision (robot overlaps obstacle)",
            )
        )
    return symbols


def _path_rows(runs: Sequence[Run]) -> int:
    return len(runs) if len(runs) > 1 else len(runs[0].segments)


def scene_bounds(
    world: World, runs: Sequence[Run]
) -> tuple[float, float, float, float]:
    """The x and y limits around every disc and pose, with a margin."""
    xs: list[float] = [0.0]
    ys: list[float] = [0.0]
    for disc in world.statics:
        xs += [disc.x - disc.radius, disc.x + disc.radius]
        ys += [disc.y - disc.radius, disc.y + disc.radius + 0.3]  # room for labels
    r = world.robot_radius
    for run in runs:
        for frame in run.frames:
            xs += [frame.pose.x - r, frame.pose.x + r]
            ys += [frame.pose.y - r, frame.pose.y + r]
    margin = 0.35
    x0, x1 = min(xs) - margin, max(xs) + margin
    y0, y1 = min(ys) - margin, max(ys) + margin
    if x1 - x0 < 1.0:
        x0, x1 = x0 - 0.5, x1 + 0.5
    if y1 - y0 < 1.0:
        y0, y1 = y0 - 0.5, y1 + 0.5
    return (x0, x1, y0, y1)
