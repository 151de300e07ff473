"""Pictures of the vacuum domain: position, battery and dirt over time.

The vacuum robot lives on a line, so its run is drawn as time series of
percept attributes rather than a path: the top row is the robot's position
(``^x``) with the cells, the dock and the doors as horizontal lines; the
middle row its battery, with the knowledge file's ``low-battery`` parameter
as a dashed line; the bottom row each cell's dirt and each door's opening.
The x axis counts simulated states as a task plan does (the state shared by
consecutive motion plans appears in both); dotted lines mark where each
numbered motion plan starts, and the numbers are spelled out below (on as
many lines as they need).

Entry points: `plan_segments` (the regenerated runs of a task plan) and
`draw_vacuum`.
"""

from __future__ import annotations

import textwrap
from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from pugu.kb.load import Problem
from pugu.plans import TaskPlan
from pugu.plots.figure import PATH_COLOURS
from pugu.plots.frame import mark_motion_plans, new_figure
from pugu.simulation import Step

CAPTION_WIDTH = 100
"""Most characters on a line of the caption (it fits the 8-inch figure)."""

Segment = tuple[str, Sequence[Step]]
"""A labelled run: the intentions of one motion plan and its steps."""

ROBOT = "robot"
PLACES = {"cell": "-", "dock": "--", "door": ":"}
"""Entity types drawn as positions, with their line styles."""


def plan_segments(problem: Problem, plan: TaskPlan) -> list[Segment]:
    """Each motion plan of `plan`, in order, with its regenerated steps."""
    return [
        (" ".join(i.text() for i in m.intentions), list(m.trajectory(problem)))
        for m in plan.motion_plans
    ]


def draw_vacuum(
    segments: Sequence[Segment], title: str, low_battery: float | None = None
) -> Figure:
    """Position, battery, and dirt and door opening along `segments`."""
    steps = [step for _, run in segments for step in run]
    if not steps:
        raise ValueError("nothing to draw: expected at least one step")
    figure = new_figure(8.0, 7.0)
    position, battery, levels = figure.subplots(3, 1, sharex=True)
    xs = list(range(len(steps)))
    _positions(position, steps, xs)
    _battery(battery, steps, xs, low_battery)
    _levels(levels, steps, xs)
    mark_motion_plans((position, battery, levels), [len(run) for _, run in segments])
    levels.set_xlabel("simulated state")
    figure.suptitle(title, fontsize="medium")
    figure.supxlabel(_caption(segments), fontsize="small")
    return figure


def _series(steps: Sequence[Step], kind: str, ident: str, attr: str) -> list[float]:
    values: list[float] = []
    for step in steps:
        percept = step.state.percepts.get(kind, ident)
        value = percept.attr(attr) if percept is not None else None
        values.append(float(value) if isinstance(value, float | int) else float("nan"))
    return values


def _positions(ax: Axes, steps: Sequence[Step], xs: list[int]) -> None:
    first = steps[0].state.percepts
    for kind, style in PLACES.items():
        for percept in first.of_kind(kind):
            where = percept.attr("x")
            if not isinstance(where, float | int):
                continue
            surface = percept.attr("surface")
            label = f"{kind} {percept.ident}" + (
                f" ({surface})" if isinstance(surface, str) else ""
            )
            ax.axhline(float(where), color="#808b96", linestyle=style, linewidth=1.0)
            ax.annotate(
                label,
                (0, float(where)),
                xytext=(2, 2),
                textcoords="offset points",
                fontsize="x-small",
                color="#566573",
            )
    for number, robot in enumerate(first.of_kind(ROBOT)):
        ax.plot(
            xs,
            _series(steps, ROBOT, robot.ident, "x"),
            color=PATH_COLOURS[number % len(PATH_COLOURS)],
            linewidth=1.8,
            label=f"{robot.ident} position",
        )
    ax.set_ylabel("x (m)")
    ax.legend(loc="best", fontsize="small", frameon=False)


def _battery(ax: Axes, steps: Sequence[Step], xs: list[int], low: float | None) -> None:
    for number, robot in enumerate(steps[0].state.percepts.of_kind(ROBOT)):
        ax.plot(
            xs,
            _series(steps, ROBOT, robot.ident, "battery"),
            color=PATH_COLOURS[number % len(PATH_COLOURS)],
            linewidth=1.8,
            label=f"{robot.ident} battery",
        )
    if low is not None:
        ax.axhline(low, color="#c0392b", linestyle="--", linewidth=1.0, label="low")
    ax.set_ylabel("battery")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(loc="best", fontsize="small", frameon=False)


def _levels(ax: Axes, steps: Sequence[Step], xs: list[int]) -> None:
    first = steps[0].state.percepts
    lines = [("cell", c.ident, "dirt") for c in first.of_kind("cell")]
    lines += [("door", d.ident, "open") for d in first.of_kind("door")]
    for number, (kind, ident, attr) in enumerate(lines):
        ax.plot(
            xs,
            _series(steps, kind, ident, attr),
            color=PATH_COLOURS[(number + 1) % len(PATH_COLOURS)],
            linewidth=1.4,
            linestyle="-" if kind == "cell" else "--",
            label=f"{ident} {attr}",
        )
    ax.set_ylabel("dirt / opening")
    ax.set_ylim(-0.05, 1.05)
    if lines:
        ax.legend(loc="best", fontsize="small", frameon=False)


def _caption(segments: Sequence[Segment]) -> str:
    """The motion plans by number, wrapped to the figure's width."""
    text = "   ".join(
        f"{number} {label}" for number, (label, _) in enumerate(segments, 1)
    )
    return "\n".join(textwrap.wrap(text, CAPTION_WIDTH, break_on_hyphens=False))
