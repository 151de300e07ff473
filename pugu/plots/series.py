"""Time series of a run: veracities, state, controls and utility, state by state.

The x axis counts simulated states as a task plan does (the state shared by
consecutive motion plans appears at the end of one and the start of the
next). The top row shows the veracities of the beliefs asked for (the goals
and the motion plans' targets); then every numeric attribute that changes
along the run, grouped by entity (`pugu.plots.changes`; any domain, the
rover's egocentric distances and angles as the vacuum's position and
battery); then one row per control attribute (one line per entity; the last
state of a motion plan has no control, so its lines break there), and at
the bottom the utility: each non-zero motive value as a
stem (green positive, red negative) and the running total. Dotted lines mark
where each numbered motion plan starts; the numbers are spelled out below.
A control row names its unit (`control_unit`): a control is a change per
cycle, and the rover's are known (world units or degrees per cycle).

`draw_compared_series` sets several runs side by side on the same rows
(``pugu plot --series --compare``): one colour per run, the veracities and
controls as above and each run's running utility, with every run's states
and utility spelled out below (docs/images/mooring-pid.png).

Entry points: `draw_series`, `draw_compared_series`.
"""

from __future__ import annotations

import math
import textwrap
from collections.abc import Sequence

from matplotlib.axes import Axes
from matplotlib.figure import Figure

from pugu.mind.beliefs import BeliefKey, key_text
from pugu.plots.changes import StateRow, StateRows, state_rows
from pugu.plots.figure import OBSTACLE_COLOUR, PATH_COLOURS, TARGET_COLOUR
from pugu.plots.frame import mark_motion_plans, new_figure
from pugu.plots.world import Run
from pugu.processing import EntityAttr
from pugu.simulation import Step


def draw_series(run: Run, beliefs: Sequence[BeliefKey], title: str) -> Figure:
    """The veracities of `beliefs`, the controls and the utility along `run`."""
    steps = [step for segment in run.segments for step in segment.steps]
    controls = _controls(steps)
    attributes = sorted({attr for (_, _, attr) in controls})
    state = state_rows(steps, controls)
    rows = 2 + len(state.rows) + len(attributes)
    figure = new_figure(8.0, 1.2 + (1.55 if rows <= 6 else 1.25) * rows)
    axes: list[Axes] = list(figure.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])
    xs = list(range(len(steps)))
    _veracities(axes[0], steps, beliefs, xs)
    for ax, row in zip(axes[1:], state.rows, strict=False):
        _state_row(ax, row, xs)
    for ax, attr in zip(axes[1 + len(state.rows) : -1], attributes, strict=True):
        _control_row(ax, steps, [c for c in controls if c[2] == attr], xs, attr)
    _utility_row(axes[-1], steps, xs)
    if len(run.segments) >= 2:
        mark_motion_plans(axes, [len(segment.steps) for segment in run.segments])
    figure.suptitle(title, fontsize="medium")
    figure.supxlabel(_caption(run, state), fontsize="small")
    return figure


def draw_compared_series(
    runs: Sequence[Run], beliefs: Sequence[BeliefKey], title: str
) -> Figure:
    """The veracities, controls and running utility of each of `runs`, overlaid."""
    steps = [[step for s in run.segments for step in s.steps] for run in runs]
    controls = sorted({key for run in steps for key in _controls(run)})
    attributes = sorted({attr for (_, _, attr) in controls})
    rows = 2 + len(attributes)
    figure = new_figure(8.0, 1.2 + 1.55 * rows)
    axes: list[Axes] = list(figure.subplots(rows, 1, sharex=True, squeeze=False)[:, 0])
    for number, (run, run_steps) in enumerate(zip(runs, steps, strict=True)):
        colour = PATH_COLOURS[number % len(PATH_COLOURS)]
        xs = list(range(len(run_steps)))
        for index, belief in enumerate(beliefs):
            axes[0].plot(
                xs,
                [step.state.beliefs.veracity(belief) for step in run_steps],
                color=colour,
                linestyle=_STYLES[index % len(_STYLES)],
                linewidth=1.4,
                label=f"{run.label}: {key_text(belief)}",
            )
        for ax, attr in zip(axes[1:-1], attributes, strict=True):
            keys = [c for c in controls if c[2] == attr]
            _compared_controls(ax, run.label, run_steps, keys, colour)
        axes[-1].step(
            xs, _running(run_steps), where="post", color=colour, label=run.label
        )
    axes[0].set_ylabel("veracity")
    axes[0].set_ylim(-0.05, 1.05)
    for ax, attr in zip(axes[1:], [*attributes, "utility (running)"], strict=True):
        ax.axhline(0.0, color="#aab7b8", linewidth=0.6)
        ax.set_ylabel(attr)
    for ax in axes:
        _legend(ax)
    figure.suptitle(title, fontsize="medium")
    runs_text = "; ".join(
        f"{r.label}: {r.states} states, utility {r.utility:g}" for r in runs
    )
    figure.supxlabel(f"simulated state; {runs_text}", fontsize="small")
    return figure


_STYLES = ("-", "--", ":", "-.")
"""Line styles telling apart the beliefs, or entities, of one compared run."""


def _compared_controls(
    ax: Axes, label: str, steps: Sequence[Step], keys: Sequence[EntityAttr], colour: str
) -> None:
    xs = list(range(len(steps)))
    for index, key in enumerate(keys):
        ax.step(
            xs,
            [dict(step.controls).get(key, math.nan) for step in steps],
            where="post",
            color=colour,
            linestyle=_STYLES[index % len(_STYLES)],
            linewidth=1.4,
            label=f"{label}: {key[1]} ^{key[2]}",
        )


def _running(steps: Sequence[Step]) -> list[float]:
    """The utility summed up to each step."""
    running: list[float] = []
    total = 0.0
    for step in steps:
        total += sum(e.value for e in step.utilities)
        running.append(total)
    return running


def _controls(steps: Sequence[Step]) -> list[EntityAttr]:
    """Every control written with a non-zero value at some step, sorted."""
    seen = {key for step in steps for key, value in step.controls if value != 0.0}
    return sorted(seen)


def _veracities(
    ax: Axes, steps: Sequence[Step], beliefs: Sequence[BeliefKey], xs: list[int]
) -> None:
    for number, key in enumerate(beliefs):
        ax.plot(
            xs,
            [step.state.beliefs.veracity(key) for step in steps],
            color=PATH_COLOURS[number % len(PATH_COLOURS)],
            linewidth=1.4,
            label=key_text(key),
        )
    ax.set_ylabel("veracity")
    ax.set_ylim(-0.05, 1.05)
    _legend(ax)


def _state_row(ax: Axes, row: StateRow, xs: list[int]) -> None:
    for number, line in enumerate(row.lines):
        ax.plot(
            xs,
            list(line.values),
            color=PATH_COLOURS[number % len(PATH_COLOURS)],
            linewidth=1.4,
            label=line.label,
        )
    ax.set_ylabel(row.label, fontsize="small")
    _legend(ax)


def _control_row(
    ax: Axes,
    steps: Sequence[Step],
    keys: Sequence[EntityAttr],
    xs: list[int],
    attr: str,
) -> None:
    for number, key in enumerate(keys):
        values = [dict(step.controls).get(key, math.nan) for step in steps]
        ax.step(
            xs,
            values,
            where="post",
            color=PATH_COLOURS[number % len(PATH_COLOURS)],
            linewidth=1.4,
            label=f"{key[1]} ^{attr}",
        )
    ax.axhline(0.0, color="#aab7b8", linewidth=0.6)
    ax.set_ylabel(f"{attr}\n({control_unit(attr)})")
    _legend(ax)


CONTROL_UNITS = {
    "move-rate": "units/cycle",
    "turn-rate": "deg/cycle",
    "speed": "m/cycle",
}
"""Units of the shipped domains' controls (docs/language.md, "Units")."""


def control_unit(attr: str) -> str:
    """The unit of control `attr`: a known one, else a change per cycle.

    The architecture has no units (an attribute means what the knowledge
    says), but every control is applied once a cycle.
    """
    return CONTROL_UNITS.get(attr, "per cycle")


def _utility_row(ax: Axes, steps: Sequence[Step], xs: list[int]) -> None:
    values = [sum(e.value for e in step.utilities) for step in steps]
    total = 0.0
    running: list[float] = []
    for value in values:
        total += value
        running.append(total)
    for sign, colour, label in (
        (1, TARGET_COLOUR, "motive value > 0"),
        (-1, OBSTACLE_COLOUR, "motive value < 0"),
    ):
        points = [(x, v) for x, v in zip(xs, values, strict=True) if v * sign > 0]
        if points:
            ax.vlines(
                [x for x, _ in points], 0.0, [v for _, v in points], colors=colour
            )
            ax.plot(
                [x for x, _ in points],
                [v for _, v in points],
                linestyle="none",
                marker="o",
                markersize=3,
                color=colour,
                label=label,
            )
    ax.step(xs, running, where="post", color="black", linewidth=1.4, label="total")
    ax.axhline(0.0, color="#aab7b8", linewidth=0.6)
    ax.set_ylabel("utility")
    _legend(ax)


def _caption(run: Run, state: StateRows) -> str:
    plans = "  ".join(
        f"{number}: {segment.label}" for number, segment in enumerate(run.segments, 1)
    )
    text = f"simulated state; motion plans {plans}"
    if not state.by_entity:
        text += "; state attributes by type, one line per entity"
    if state.left_out:
        text += f" ({state.left_out} more attributes that change not drawn)"
    return "\n".join(textwrap.wrap(text, 110))


def _legend(ax: Axes) -> None:
    ax.legend(
        loc="upper left",
        bbox_to_anchor=(1.01, 1.0),
        fontsize="x-small",
        frameon=False,
    )
    ax.grid(True, color="#e5e7e9", linewidth=0.6)
