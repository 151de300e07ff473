"""Notebook renderings of mental structures: HTML tables and IPython text.

Jupyter shows an object through its ``_repr_html_`` method and IPython's
text display through ``_repr_pretty_``; `State`, `TaskPlan`, `PlanResult`
and the API's `Trajectory` define both as one-line calls of the functions
here (the records below the faces through `pugu.display`, which looks them
up by name, so that no value imports this module). A task plan is the
paper's Table 3 as nested tables (Initial, Goals, Down, Before, Mplan,
After, Right, Final); a state is a table of beliefs with veracities and
attributes, and one of percepts; a trajectory is a summary and one row per
step. Every piece of text is HTML-escaped, since entity names and symbols
come from knowledge files.

The records do not carry the satisfaction threshold, so the belief lists
(which show satisfied beliefs, as the command line does) use the default
one unless a threshold is passed.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from html import escape
from typing import TYPE_CHECKING, Protocol, cast

from pugu.mind.beliefs import Belief, Percept
from pugu.mind.semantics import satisfied
from pugu.mind.state import State
from pugu.settings import Settings

if TYPE_CHECKING:
    from pugu.plans import PlanNode, PlanResult, TaskPlan
    from pugu.simulation import Simulation, Step

THRESHOLD = Settings().satisfaction_threshold
"""The default satisfaction threshold, for records that do not carry one."""

_STYLE = (
    "<style>.pugu table{border-collapse:collapse;margin:0.2em 0}"
    ".pugu th,.pugu td{border:1px solid #d5d8dc;padding:2px 6px;"
    "text-align:left;vertical-align:top}"
    ".pugu th{background:#f4f6f7}.pugu .dim{color:#808b96}"
    ".pugu code{white-space:nowrap}</style>"
)


class _Printer(Protocol):
    def text(self, text: str) -> object: ...


def pretty(printer: object, text: str) -> None:
    """Write `text` through an IPython pretty printer (its ``text`` method)."""
    cast(_Printer, printer).text(text)


def _value(value: float | str) -> str:
    return value if isinstance(value, str) else f"{value:.6g}"


def _attrs(attrs: Iterable[tuple[str, float | str]]) -> str:
    return " ".join(f"^{name} {_value(value)}" for name, value in attrs)


def _code(text: str) -> str:
    return f"<code>{escape(text)}</code>"


def _wrap(body: str) -> str:
    return f'<div class="pugu">{_STYLE}{body}</div>'


def _table(caption: str, head: Sequence[str], rows: Iterable[Sequence[str]]) -> str:
    """A table whose cells are already HTML; the caption and head are escaped."""
    header = "".join(f"<th>{escape(h)}</th>" for h in head)
    body = "".join(
        "<tr>" + "".join(f"<td>{cell}</td>" for cell in row) + "</tr>" for row in rows
    )
    return (
        f"<table><caption>{escape(caption)}</caption>"
        f"<thead><tr>{header}</tr></thead><tbody>{body}</tbody></table>"
    )


def _satisfied(state: State, threshold: float) -> list[Belief]:
    return [b for b in state.beliefs if satisfied(b.veracity, threshold)]


# States


def state_html(state: State, threshold: float = THRESHOLD) -> str:
    """A state as two tables: its beliefs, then its percepts."""
    beliefs = _table(
        _state_caption(state, threshold),
        ("belief", "veracity", "satisfied", "attributes"),
        (
            (
                _code(b.text()),
                f"{b.veracity:.4f}",
                "yes" if satisfied(b.veracity, threshold) else "",
                escape(_attrs(b.attrs)),
            )
            for b in state.beliefs
        ),
    )
    percepts = _table(
        "percepts",
        ("type", "id", "attributes"),
        (
            (escape(p.kind), escape(p.ident), escape(_attrs(p.attrs)))
            for p in state.percepts.items
        ),
    )
    return _wrap(beliefs + percepts)


def _state_caption(state: State, threshold: float) -> str:
    count = len(_satisfied(state, threshold))
    return (
        f"State: {len(state.percepts.items)} percepts, {len(state.beliefs)} beliefs "
        f"({count} satisfied at veracity >= {threshold:g})"
    )


def state_text(state: State, threshold: float = THRESHOLD) -> str:
    """A state as lines: a summary, the beliefs, then the percepts."""
    lines = [_state_caption(state, threshold), "beliefs:"]
    for belief in state.beliefs:
        mark = "  satisfied" if satisfied(belief.veracity, threshold) else ""
        attrs = _attrs(belief.attrs)
        lines.append(
            f"  {belief.text()}  {belief.veracity:.4f}{mark}"
            + (f"  {attrs}" if attrs else "")
        )
    lines.append("percepts:")
    lines += [f"  {_percept_text(p)}" for p in state.percepts.items]
    return "\n".join(lines)


def _percept_text(percept: Percept) -> str:
    attrs = _attrs(percept.attrs)
    return f"({percept.kind} ^id {percept.ident}{' ' + attrs if attrs else ''})"


# Task plans


def _beliefs_html(state: State, threshold: float) -> str:
    found = _satisfied(state, threshold)
    if not found:
        return '<span class="dim">()</span>'
    return " ".join(_code(b.text()) for b in found)


def node_html(node: PlanNode, threshold: float = THRESHOLD) -> str:
    """One plan node (paper Table 3) as a table, its subplans nested."""
    rows: list[tuple[str, str]] = [
        ("Initial", _beliefs_html(node.initial, threshold)),
        ("Goals", " ".join(_code(g.text()) for g in node.goals)),
    ]
    if node.down is not None:
        rows.append(("Down", node_html(node.down, threshold)))
    if node.motion is not None:
        motion = node.motion
        intentions = " ".join(_code(i.text()) for i in motion.intentions)
        forward = ", by forward chaining" if node.forward else ""
        note = escape(f"{motion.steps} states, utility {motion.utility:g}{forward}")
        rows += [
            ("Before", _beliefs_html(node.before, threshold)),
            ("Mplan", f'{intentions} <span class="dim">{note}</span>'),
            ("After", _beliefs_html(node.after, threshold)),
        ]
    if node.right is not None:
        rows.append(("Right", node_html(node.right, threshold)))
    rows.append(("Final", _beliefs_html(node.final, threshold)))
    body = "".join(f"<tr><th>{escape(k)}</th><td>{v}</td></tr>" for k, v in rows)
    return f"<table><tbody>{body}</tbody></table>"


def task_plan_html(plan: TaskPlan, threshold: float = THRESHOLD) -> str:
    """A task plan: its heading and its tree as nested tables."""
    from pugu.trace.render import plan_heading

    return _wrap(
        f"<p>{escape(plan_heading(plan))}</p>{node_html(plan.root, threshold)}"
    )


def task_plan_text(plan: TaskPlan, threshold: float = THRESHOLD) -> str:
    """A task plan as the command line prints it (Table 3)."""
    from pugu.trace.render import plan_heading, render_plan

    return plan_heading(plan) + "\n" + render_plan(plan, threshold)


def plan_result_html(result: PlanResult, threshold: float = THRESHOLD) -> str:
    """A planning result: its status, then each plan, the best one open."""
    from pugu.trace.render import plan_heading, result_summary

    parts = [f"<p><b>{escape(result_summary(result))}</b></p>"]
    for rank, plan in enumerate(result.plans, 1):
        opened = " open" if rank == 1 else ""
        parts.append(
            f"<details{opened}><summary>{escape(plan_heading(plan, rank))}</summary>"
            f"{node_html(plan.root, threshold)}</details>"
        )
    return _wrap("".join(parts))


def plan_result_text(result: PlanResult, threshold: float = THRESHOLD) -> str:
    """A planning result as ``pugu plan`` prints it."""
    from pugu.trace.render import plan_heading, render_plan, result_summary

    blocks = [
        plan_heading(plan, rank) + "\n" + render_plan(plan, threshold) + "\n"
        for rank, plan in enumerate(result.plans, 1)
    ]
    return "\n".join([*blocks, result_summary(result)])


# Trajectories


def _trajectory_summary(simulation: Simulation) -> str:
    return (
        f"{' '.join(i.text() for i in simulation.intentions)} -> "
        f"{simulation.target.text()}: {simulation.steps} states, ending "
        f"{simulation.ending.value}, utility {simulation.utility:g} "
        f"(average {simulation.average_utility:.4f})"
    )


def trajectory_html(
    simulation: Simulation, steps: Sequence[Step], threshold: float = THRESHOLD
) -> str:
    """A simulation: its summary and one row per step, in a scrolling box."""
    rows = (
        (
            str(step.index),
            _beliefs_html(step.state, threshold),
            " ".join(
                _code(a.intention.text()) + escape(f" {a.mismatch:.3f}")
                for a in step.active
            ),
            escape(
                " ".join(
                    f"{ident}^{attr} {value:.4g}"
                    for (_, ident, attr), value in step.controls
                    if value != 0.0
                )
            ),
            escape(" ".join(f"{u.motive} {u.value:g}" for u in step.utilities)),
        )
        for step in steps
    )
    table = _table(
        "steps",
        ("step", "satisfied beliefs", "active (mismatch)", "controls", "utilities"),
        rows,
    )
    return _wrap(
        f"<p>{escape(_trajectory_summary(simulation))}</p>"
        f'<div style="max-height:28em;overflow:auto">{table}</div>'
    )


def trajectory_text(
    simulation: Simulation, steps: Sequence[Step], threshold: float = THRESHOLD
) -> str:
    """A simulation as lines: the summary, then each step's satisfied beliefs."""
    lines = [_trajectory_summary(simulation)]
    for step in steps:
        beliefs = "".join(b.text() for b in _satisfied(step.state, threshold))
        utilities = " ".join(f"{u.motive} {u.value:g}" for u in step.utilities)
        lines.append(
            f"  {step.index:>3}: ({beliefs})" + (f"  {utilities}" if utilities else "")
        )
    return "\n".join(lines)
