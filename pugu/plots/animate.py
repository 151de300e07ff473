"""An animated GIF of a run: the robot driving through the world frame.

The scene is drawn once (as in the trajectory picture, with the whole path
faint) and kept as the background image; each frame then moves the robot's
disc (to scale, red while it overlaps an obstacle), its heading line, the
trail so far and the sensors, and names the step and the motion plan.
Long runs are thinned to at most `MAX_FRAMES` frames, always keeping the
first and the last state. Frames are written with matplotlib's
`PillowWriter`.

Entry point: `animate_run`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.animation import PillowWriter
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle

from pugu.errors import PugError
from pugu.plots.figure import (
    OBSTACLE_COLOUR,
    PATH_COLOURS,
    SENSOR_COLOUR,
    draw_scene,
    scene_bounds,
)
from pugu.plots.frame import figure_size, new_figure
from pugu.plots.save import written_from_scratch
from pugu.plots.world import ORIGIN, Frame, Run, World

MAX_FRAMES = 40
FPS = 10
DPI = 80


def frame_indices(count: int, limit: int = MAX_FRAMES) -> list[int]:
    """Up to `limit` evenly spread indices of `count` frames, first and last kept."""
    limit = max(2, limit)
    if count <= limit:
        return list(range(count))
    stride = (count - 1) / (limit - 1)  # at least 1, so no index repeats
    return [int(i * stride + 0.5) for i in range(limit)]


def animate_run(
    world: World, run: Run, path: Path, title: str, max_frames: int = MAX_FRAMES
) -> int:
    """Write `run` as a GIF to `path` (atomically); the number of frames."""
    if path.suffix.lower() != ".gif":
        raise PugError(f"cannot animate to {path}: expected a file name ending in .gif")
    figure, ax = _still(world, run, title)
    frames = run.frames
    (trail,) = ax.plot([], [], color=PATH_COLOURS[0], linewidth=1.8, zorder=4)
    robot = Circle((0.0, 0.0), world.robot_radius, fill=False, linewidth=1.6, zorder=6)
    ax.add_patch(robot)
    (heading,) = ax.plot([], [], color="black", linewidth=1.4, zorder=6)
    (sensors,) = ax.plot(
        [], [], linestyle="none", marker="D", markersize=5, color=SENSOR_COLOUR
    )
    caption = figure.text(0.5, 0.9, "", ha="center", va="bottom", fontsize="small")
    labels = [s.label for s in run.segments for _ in s.frames]
    if not frames:  # a plan with no motion plan: one picture of the start
        frames = (Frame(index=0, pose=ORIGIN, movers=(), collisions=()),)
        labels = ["no motion plan"]
    indices = frame_indices(len(frames), max_frames)
    writer = PillowWriter(fps=FPS)
    with (
        written_from_scratch(path) as scratch,
        writer.saving(figure, str(scratch), DPI),
    ):
        for index in indices:
            frame = frames[index]
            _show(frame, world, robot, heading, sensors)
            trail.set_data(
                [f.pose.x for f in frames[: index + 1]],
                [f.pose.y for f in frames[: index + 1]],
            )
            caption.set_text(f"state {index + 1} of {len(frames)}: {labels[index]}")
            writer.grab_frame()
    return len(indices)


def _still(world: World, run: Run, title: str) -> tuple[Figure, Axes]:
    """A figure whose background is the scene, rendered once, and a bare axes.

    Drawing the axes, its ticks and labels is most of the cost of a frame, so
    the scene is drawn once, kept as an image behind the figure, and the
    axes (same place, same limits: there is no layout engine to move it)
    keeps only what moves.
    """
    bounds = scene_bounds(world, [run])
    width, height = figure_size(bounds, 0)
    figure = new_figure(width - 2.5, height + 0.3, DPI, constrained=False)
    ax = figure.add_subplot()
    figure.subplots_adjust(left=0.1, right=0.98, bottom=0.12, top=0.86)
    draw_scene(ax, world, bounds)
    frames = run.frames
    ax.plot(
        [f.pose.x for f in frames],
        [f.pose.y for f in frames],
        color=PATH_COLOURS[0],
        alpha=0.25,
        linewidth=1.2,
    )
    heading = figure.suptitle(title, y=0.99, fontsize="small")
    figure.canvas.draw()
    background = np.asarray(figure.canvas.buffer_rgba()).copy()  # type: ignore[attr-defined]
    for artist in [*ax.patches, *ax.lines, *ax.texts, *ax.collections]:
        artist.remove()
    ax.set_axis_off()
    heading.set_visible(False)
    figure.figimage(background, origin="upper", zorder=0)
    ax.set_zorder(1)  # above the background image
    return figure, ax


def _show(
    frame: Frame, world: World, robot: Circle, heading: Line2D, sensors: Line2D
) -> None:
    """Move the robot's disc, heading line and sensors to `frame`."""
    pose = frame.pose
    robot.set_center((pose.x, pose.y))
    robot.set_edgecolor(OBSTACLE_COLOUR if frame.collisions else "black")
    robot.set_linewidth(2.4 if frame.collisions else 1.6)
    reach = max(world.robot_radius, 0.1) * 1.8
    direction = math.radians(pose.heading)
    heading.set_data(
        [pose.x, pose.x + reach * math.cos(direction)],
        [pose.y, pose.y + reach * math.sin(direction)],
    )
    sensors.set_data([d.x for d in frame.movers], [d.y for d in frame.movers])
