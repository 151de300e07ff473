"""Pictures of an execution: the executed path beside the first planned one.

The planned path is reconstructed from the first plan's predicted controls
(translate forward by ``^move-rate``, then rotate by ``^turn-rate``), the
executed one is the world's true pose, cycle by cycle. Obstacles, targets
and sensors are drawn to scale where they are at the end of the run, and
the robot's disc at its end pose; the axes are in world units, and the
legend (right of the axes) names every symbol drawn.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from matplotlib.animation import PillowWriter
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.legend_handler import HandlerPatch
from matplotlib.patches import Circle, Patch

from pugu.errors import PugError
from pugu.execution.execute import Execution
from pugu.kb.load import Problem
from pugu.plots.frame import legend_circle, new_figure
from pugu.plots.save import DPI, save_figure, written_from_scratch

Points = list[tuple[float, float]]
COLOURS = {"obstacle": "#c0504d", "target": "#4f81bd"}
OTHER = "#9bbb59"
ROLES = {"obstacle": "obstacle", "target": "target site"}
"""What the legend calls the objects of each role (any other: ``object``)."""
ROBOT_RADIUS = 0.15


def planned_path(result: Execution) -> Points:
    """The first plan's path in the world frame, from the origin."""
    x = y = heading = 0.0
    points = [(x, y)]
    for steps in result.plans[0] if result.plans else ():
        for step in steps:
            controls = {
                attr: v for (kind, _, attr), v in step.controls if kind == "robot"
            }
            rad = math.radians(heading)
            x += controls.get("move-rate", 0.0) * math.cos(rad)
            y += controls.get("move-rate", 0.0) * math.sin(rad)
            heading += controls.get("turn-rate", 0.0)
            points.append((x, y))
    return points


def draw_execution(
    problem: Problem, result: Execution, output: Path | None, animate: Path | None
) -> None:
    """Write a PNG (`output`) and/or a GIF (`animate`) of `result`."""
    if animate is not None and animate.suffix.lower() != ".gif":
        raise PugError(f"cannot animate to {animate}: expected a name ending in .gif")
    figure, ax = _scene(problem, result)
    executed = [(t.x, t.y) for t in result.path]
    if output is not None:
        ax.plot(*zip(*executed, strict=True), color="black", label="executed")
        ax.add_patch(
            Circle(executed[-1], ROBOT_RADIUS, fill=False, linewidth=1.2, zorder=5)
        )
        _legend(ax, problem, result, robot=True)
        save_figure(figure, output)
    if animate is not None:
        _animate(figure, ax, executed, animate)


def _scene(problem: Problem, result: Execution) -> tuple[Figure, Axes]:
    figure = new_figure(*_size(result))
    ax = figure.add_subplot()
    ax.set_aspect("equal")
    ax.set_xlabel("x (world units)")
    ax.set_ylabel("y (world units)")
    for place in result.path[-1].places:
        role = _role(problem, place.ident)
        colour = COLOURS.get(role, OTHER)
        ax.add_patch(Circle((place.x, place.y), place.radius, color=colour, alpha=0.5))
        ax.annotate(place.ident, (place.x, place.y), ha="center", fontsize="small")
    ax.plot(
        *zip(*planned_path(result), strict=True), "--", color="grey", label="planned"
    )
    ok = "success" if result.success else "failure"
    ax.set_title(
        f"{problem.name}: {ok}, {result.cycles} cycles, "
        f"{result.collisions} collisions, {result.replans} replans",
        fontsize="small",
    )
    ax.autoscale_view()
    return figure, ax


def _size(result: Execution) -> tuple[float, float]:
    """A figure that fits the scene at equal aspect, with the legend beside it."""
    places = result.path[-1].places
    xs = [t.x for t in result.path] + [
        p.x + s * p.radius for p in places for s in (-1, 1)
    ]
    ys = [t.y for t in result.path] + [
        p.y + s * p.radius for p in places for s in (-1, 1)
    ]
    span_x = max(max(xs) - min(xs), 1.0)
    span_y = max(max(ys) - min(ys), 1.0)
    width = 5.2
    return width + 2.2, max(2.8, min(6.0, width * span_y / span_x + 1.4))


def _legend(ax: Axes, problem: Problem, result: Execution, robot: bool) -> None:
    """The objects' roles drawn, the paths, and the robot's disc at the end."""
    roles = sorted({_role(problem, p.ident) for p in result.path[-1].places})
    handles: list[Any] = [
        Patch(
            color=COLOURS.get(role, OTHER), alpha=0.5, label=ROLES.get(role, "object")
        )
        for role in roles
    ]
    handles += [line for line in ax.get_lines() if str(line.get_label())[:1] != "_"]
    if robot:
        handles.append(Circle((0, 0), fill=False, linewidth=1.2, label="robot at end"))
    ax.legend(
        handles=handles,
        handler_map={Circle: HandlerPatch(patch_func=legend_circle)},
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize="small",
        frameon=False,
    )


def _role(problem: Problem, ident: str) -> str:
    for percept in problem.percepts:
        if percept.ident == ident:
            role = dict(percept.attrs).get("type", percept.kind)
            return str(role)
    return "obstacle"  # added by a surprise


def _animate(figure: Figure, ax: Axes, executed: Points, path: Path) -> None:
    (trail,) = ax.plot([], [], color="black", label="executed")
    robot = Circle(executed[0], ROBOT_RADIUS, fill=False, linewidth=1.5)
    ax.add_patch(robot)
    ax.legend(loc="best", fontsize="small")
    writer = PillowWriter(fps=10)
    stride = max(1, -(-len(executed) // 40))  # at most 40 frames
    with (
        written_from_scratch(path) as scratch,
        writer.saving(figure, str(scratch), DPI),
    ):
        for index in range(0, len(executed), stride):
            trail.set_data(*zip(*executed[: index + 1], strict=True))
            robot.center = executed[index]
            writer.grab_frame()
