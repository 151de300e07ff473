"""Text renderings of mental structures: task plans as in the paper's Table 3.

A task plan prints as nested blocks: ``Initial``, ``Goals``, ``Down`` (a
nested block), ``Before``, ``Mplan``, ``After``, ``Right`` (a nested block)
and ``Final``. Belief lists hold the beliefs at or above the satisfaction
threshold, sorted by key; with ``detail`` each belief shows its veracity and
attributes, and each motion plan its steps and utility.
"""

from __future__ import annotations

from typing import Any

from pugu.mind.beliefs import Belief
from pugu.mind.semantics import satisfied
from pugu.mind.state import State
from pugu.plans import MotionPlan, PlanNode, PlanResult, TaskPlan


def satisfied_beliefs(state: State, threshold: float) -> list[Belief]:
    """The beliefs of `state` at or above `threshold`, sorted by key."""
    return [b for b in state.beliefs if satisfied(b.veracity, threshold)]


def _belief_text(belief: Belief, detail: bool) -> str:
    if not detail:
        return belief.text()
    attrs = "".join(
        f" ^{k} {v:.4g}" if isinstance(v, float) else f" ^{k} {v}"
        for k, v in belief.attrs
    )
    return f"{belief.text()[:-1]}{attrs} :veracity {belief.veracity:.4f})"


def _beliefs_line(state: State, threshold: float, detail: bool) -> str:
    items = [_belief_text(b, detail) for b in satisfied_beliefs(state, threshold)]
    return f"({''.join(items)})"


def _mplan_line(motion: MotionPlan, detail: bool) -> str:
    text = f"({''.join(i.text() for i in motion.intentions)})"
    if detail:
        text += f"  ; {motion.steps} states, utility {motion.utility:g}"
    return text


def render_node(
    node: PlanNode, threshold: float, detail: bool = False, indent: int = 0
) -> list[str]:
    """The lines of one plan node and its subplans."""
    pad = " " * indent
    line = _beliefs_line
    lines = [
        f"{pad}Initial: {line(node.initial, threshold, detail)}",
        f"{pad}Goals:   ({''.join(g.text() for g in node.goals)})",
    ]
    if node.down is not None:
        lines.append(f"{pad}Down:")
        lines += render_node(node.down, threshold, detail, indent + 2)
    if node.motion is not None:
        lines += [
            f"{pad}Before:  {line(node.before, threshold, detail)}",
            f"{pad}Mplan:   {_mplan_line(node.motion, detail)}",
            f"{pad}After:   {line(node.after, threshold, detail)}",
        ]
    if node.right is not None:
        lines.append(f"{pad}Right:")
        lines += render_node(node.right, threshold, detail, indent + 2)
    lines.append(f"{pad}Final:   {line(node.final, threshold, detail)}")
    return lines


def render_plan(plan: TaskPlan, threshold: float, detail: bool = False) -> str:
    """A task plan as the paper's Table 3, one field per line."""
    return "\n".join(render_node(plan.root, threshold, detail))


def node_json(node: PlanNode, threshold: float) -> dict[str, Any]:
    """A plan node as ``{initial, goals, down, before, mplan, after, right, final}``."""

    def texts(state: State) -> list[str]:
        return [b.text() for b in satisfied_beliefs(state, threshold)]

    return {
        "initial": texts(node.initial),
        "goals": [g.text() for g in node.goals],
        "down": node_json(node.down, threshold) if node.down else None,
        "before": texts(node.before),
        "mplan": [i.text() for i in node.motion.intentions] if node.motion else None,
        "after": texts(node.after),
        "right": node_json(node.right, threshold) if node.right else None,
        "final": texts(node.final),
    }


def count(number: int, noun: str) -> str:
    """``1 plan``, ``2 plans``: a number with its noun in the right form."""
    return f"{number} {noun}" if number == 1 else f"{number} {noun}s"


def plan_heading(plan: TaskPlan, rank: int | None = None) -> str:
    """``Plan 1: average utility 0.1020 (utility 10 over 98 states, ...)``."""
    name = "Task plan" if rank is None else f"Plan {rank}"
    return (
        f"{name}: average utility {plan.average_utility:.4f} "
        f"(utility {plan.utility:g} over {count(plan.steps, 'state')}, "
        f"{count(len(plan.motion_plans), 'motion plan')})"
        + ("" if plan.complete else ", leaves goals unachieved")
    )


def result_summary(result: PlanResult) -> str:
    """``status: solved; 1 plan, 2 nodes, 2 simulations, 98 simulated states``."""
    stats = result.stats
    limit = f" ({result.limit})" if result.limit else ""
    return (
        f"status: {result.status.value}{limit}; {count(len(result.plans), 'plan')}, "
        f"{count(stats.nodes, 'node')}, {count(stats.simulations, 'simulation')}, "
        f"{count(stats.simulated_states, 'simulated state')}"
    )
