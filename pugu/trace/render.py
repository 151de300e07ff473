"""Text renderings of mental structures: task plans as in the paper's Table 3.

A task plan prints as nested blocks: ``Initial``, ``Goals``, ``Down`` (a
nested block), ``Before``, ``Mplan``, ``After``, ``Right`` (a nested block)
and ``Final``. Belief lists hold the beliefs at or above the satisfaction
threshold, sorted by key; with ``detail`` each belief shows its veracity and
attributes, and each motion plan its steps and utility. What holds at a
plan's end (which top-level goals, which were achieved and then undone, how
many states had negative utility) is `outcome_lines` in text, for ``pugu plan
--detail``, and `outcome_json` in JSON, for ``--json`` and the trace.
"""

from __future__ import annotations

from typing import Any

from pugu.mind.beliefs import Belief, key_text
from pugu.mind.semantics import satisfied
from pugu.mind.state import State
from pugu.plans import MotionPlan, PlanNode, PlanResult, TaskPlan
from pugu.sampling import SampleStats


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


def _mplan_line(motion: MotionPlan, detail: bool, forward: bool) -> str:
    text = f"({''.join(i.text() for i in motion.intentions)})"
    notes = [f"{motion.steps} states, utility {motion.utility:g}"] if detail else []
    if motion.samples is not None:
        notes.append(_expected(motion.samples))
    if forward:
        notes.append(FORWARD_NOTE)
    return f"{text}  ; {', '.join(notes)}" if notes else text


def _expected(samples: SampleStats) -> str:
    """``expected 0.1025, sd 0.0587, over 16 sampled futures``."""
    return (
        f"expected {samples.mean:.4f}, sd {samples.spread:.4f}, over "
        f"{count(samples.count, 'sampled future')}"
    )


def sampled_lines(plan: TaskPlan) -> list[str]:
    """What a sampled plan's futures say, after its heading; none if unsampled.

    ``Sampled:`` the expected average utility and its standard deviation
    (and the risk-aware score when ``plan-risk`` is set); ``Risk:`` each
    belief that cost utility in some futures, with how many.
    """
    samples = plan.samples
    if samples is None:
        return []
    line = f"Sampled: average utility {_expected(samples)}"
    if samples.risk:
        line += f"; score {samples.score:.4f} (plan-risk {samples.risk:g})"
    lines = [line]
    for belief, number in samples.negative:
        lines.append(
            f"Risk:    {belief} costs utility in {number} of "
            f"{count(samples.count, 'sampled future')}"
        )
    return lines


FORWARD_NOTE = "by forward chaining"
"""How Table 3 marks a motion plan the forward-chaining fallback chose."""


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
            f"{pad}Mplan:   {_mplan_line(node.motion, detail, node.forward)}",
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
        "forward": node.forward,
    }


def outcome_json(plan: TaskPlan) -> dict[str, Any]:
    """What holds at a plan's end: ``goals_held``, ``goals_unmet``, ...

    ``goals_held`` and ``goals_unmet`` split the top-level goals (as goal
    texts) by whether they hold in the final state; ``goals_undone`` are
    goals a motion plan achieved that no longer hold there (belief texts);
    ``negative_states`` counts the simulated states with negative utility.
    The trace's ``ranking`` event (`pugu.ranking.rank`) writes the same.
    """
    return {
        "goals_held": [g.text() for g in plan.held],
        "goals_unmet": [g.text() for g in plan.unmet],
        "goals_undone": [key_text(k) for k in plan.undone],
        "negative_states": plan.negative_states,
    }


def outcome_lines(plan: TaskPlan) -> list[str]:
    """What holds at a plan's end, as lines in the style of Table 3's fields.

    ``Held:`` the top-level goals that hold in the final state; ``Unmet:``
    those that do not (only when some do not); ``Undone:`` goals a motion
    plan achieved that a later one undid (only when there are some);
    ``Utility:`` how many simulated states had negative utility.
    """
    outcome = outcome_json(plan)
    lines = [f"Held:    ({''.join(outcome['goals_held'])})"]
    if plan.unmet:
        lines.append(f"Unmet:   ({''.join(outcome['goals_unmet'])})")
    if plan.undone:
        undone = "".join(outcome["goals_undone"])
        lines.append(f"Undone:  ({undone})  ; achieved, then undone")
    negative = plan.negative_states
    states = count(negative, "state") if negative else "no state"
    lines.append(f"Utility: {states} with negative utility")
    return lines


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
        + (
            f", {count(stats.sampled_states, 'sampled state')}"
            if stats.sampled_states
            else ""
        )
    )
