"""The task search's nodes as styled lines (`pugu.explain.render`'s part).

For each node: why it exists, what was retrieved for which goal (or, for a
forward step, what applies) and what became of it; for utility-guided
search, how many passes it made, and the last pass's nodes.
"""

from __future__ import annotations

from collections.abc import Iterator

from pugu.explain.answers import Explanation
from pugu.explain.failures import succeeded
from pugu.explain.tasks import FORWARD, Candidate, Node, Pass

Line = tuple[str, str]
"""A style name (``""``, ``"bold"``, ``"dim"``, ``"yellow"``) and a text."""


def nodes_lines(e: Explanation) -> Iterator[Line]:
    """The ``Task search`` section: every node left after ``--why``."""
    if not e.nodes:
        return
    table = {n.node: n for n in e.nodes}
    yield "", ""
    yield "bold", "Task search"
    yield (
        "dim",
        (
            "  an intention is retrieved for an unsatisfied goal when its skill's "
            "target names the goal and its :elements and :tests match the state"
        ),
    )
    if e.passes:
        yield "", f"  {_passes(e.passes)}"
    for node in e.nodes:
        yield from _node(node, table)


def _passes(passes: tuple[Pass, ...]) -> str:
    """How many passes utility-guided search made, and their budgets."""
    last = passes[-1].budget
    if len(passes) == 1:
        return (
            f"utility-guided search: 1 pass, with a budget of at most {last} "
            f"motion plan{'' if last == 1 else 's'}"
        )
    return (
        f"utility-guided search: {len(passes)} passes, deepening the motion-plan "
        f"budget from {passes[0].budget} to {last}; the last pass is shown"
    )


def _node(node: Node, table: dict[int, Node]) -> Iterator[Line]:
    if node.role == FORWARD:
        outcome = "a forward-chaining step"
    else:
        outcome = "solved" if succeeded(node, table) else "not solved"
    where = "" if node.parent is None else f" of node {node.parent}"
    yield (
        "",
        f"  node {node.node} ({node.role}{where}), {outcome}: goals "
        f"{' '.join(node.goals)}",
    )
    yield "", f"    exists because {_cause(node)}"
    for reason in node.reasons:
        yield "", f"    failed: {reason}"
    yield from _forward(node.forward)
    for goal in node.unretrieved:
        yield "yellow", f"    no skill retrievable for {goal}"
    for candidate in node.candidates:
        yield "", f"    {_candidate(candidate, table)}"


def _forward(reasons: tuple[str, ...]) -> Iterator[Line]:
    """Why forward chaining started at a node, and how deep it went."""
    if not reasons:
        return
    yield "yellow", f"    fell back on forward-chaining search: {reasons[0]}"
    if len(reasons) > 1:
        yield "", f"    then went on, one motion plan deeper each time: {reasons[-1]}"


def _cause(node: Node) -> str:
    beliefs = " ".join(node.cause)
    if node.role == "down":
        verb = "does" if len(node.cause) == 1 else "do"
        return f"{node.for_intention} needs {beliefs}, which {verb} not hold"
    if node.role == "right":
        after = f" (motion plan {node.after_motion})" if node.after_motion else ""
        return f"{beliefs} still unmet after {node.for_intention}{after}"
    if node.role == FORWARD:
        return (
            f"the forward-chaining search of node {node.parent} tried an intention "
            "that applies in its state"
        )
    unsatisfied = " ".join(node.unsatisfied) or "none"
    return f"they are the problem's goals; unsatisfied: {unsatisfied}"


def _candidate(c: Candidate, table: dict[int, Node]) -> str:
    owner = table.get(c.node)
    if c.applies or (owner is not None and owner.role == FORWARD):
        parts = [f"{c.intention} applies (target {c.goal})"]
    else:
        parts = [f"{c.intention} retrieved for {c.goal}"]
    if c.unmet:
        parts.append(
            f"needs {' '.join(c.unmet)}: down subproblem "
            f"{', '.join(map(str, c.down)) or '-'}"
        )
    if c.motions:
        parts.append(f"motion plan {', '.join(map(str, c.motions))}")
    parts += [f"failed: {r}" for r in c.reasons]
    if c.solved:
        parts.append("solved the node")
    for right in c.right:
        done = right in table and succeeded(table[right], table)
        parts.append(f"right subproblem {right} {'solved' if done else 'not solved'}")
    return "; ".join(parts)
