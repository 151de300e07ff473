"""Why a traced search found no (complete) plan: the failures `pugu explain` lists.

Walked from the top node of the search's last pass: each unsolved node's
loops and failed candidates, down to the skills retrieved for nothing and
the motion plans that did not reach their targets, and the limit that
stopped the search (`pugu.explain.answers` puts them in the explanation).
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace
from typing import Any

from pugu.explain.motions import MotionSearch
from pugu.explain.reading import Trace
from pugu.explain.tasks import Node, Pass


@dataclass(frozen=True, slots=True, kw_only=True)
class Failure:
    """One reason the search found no (complete) plan."""

    kind: str  # limit, no_skill, condition, motion, loop, motion_limit, ...
    node: int | None
    intention: str | None
    beliefs: tuple[str, ...]
    detail: str
    search: int | None = None  # the motion search that failed, for kind motion


def succeeded(node: Node, nodes: dict[int, Node]) -> bool:
    """Whether the node was solved, by itself or through a right subproblem."""
    if node.solved:
        return True
    return any(
        r in nodes and succeeded(nodes[r], nodes)
        for c in node.candidates
        for r in c.right
    )


def failures_of(
    status: str | None,
    stats: dict[str, Any],
    complete: bool,
    nodes: tuple[Node, ...],
    searches: tuple[MotionSearch, ...],
    passes: tuple[Pass, ...],
    trace: Trace,
) -> tuple[Failure, ...]:
    """Why no plan achieves every goal; empty when one does or the run goes on.

    The failed nodes are walked from the top node of the last pass (`nodes`
    are that pass's), and the motion-plan limit is that pass's budget.
    """
    if status is None or trace.started.command != "plan":
        return ()
    if complete and status != "limit_reached":
        return ()
    found: list[Failure] = []
    if status == "error":
        found.append(_failure("error", f"the run failed: {stats.get('error')}"))
    if status == "interrupted":
        found.append(_failure("error", f"the run was {stats.get('error')}"))
    if status == "limit_reached":
        limit = stats.get("limit") or "a limit"
        nodes_used = stats.get("nodes", "?")
        found.append(
            _failure(
                "limit", f"the search stopped at the {limit} after {nodes_used} nodes"
            )
        )
    if complete:
        return tuple(found)
    table = {n.node: n for n in nodes}
    root = (
        table.get(passes[-1].node)
        if passes
        else next((n for n in nodes if n.parent is None), None)
    )
    if root is not None:
        found.extend(_node_failures(root, table, searches, set()))
    most = (
        passes[-1].budget if passes else trace.started.settings.get("max_motion_plans")
    )
    return tuple(
        replace(f, detail=f"{f.detail}: it would need more than {most} motion plans")
        if f.kind == "motion_limit"
        else f
        for f in found
    )


def _failure(kind: str, detail: str) -> Failure:
    return Failure(kind=kind, node=None, intention=None, beliefs=(), detail=detail)


def _node_failures(
    node: Node,
    table: dict[int, Node],
    searches: tuple[MotionSearch, ...],
    seen: set[int],
) -> Iterable[Failure]:
    """The leaves of the failure tree under `node`, depth first."""
    if node.node in seen or succeeded(node, table):
        return
    seen.add(node.node)
    for reason in node.reasons:
        if reason.startswith(("state loop", "goal loop")):
            yield Failure(
                kind="loop",
                node=node.node,
                intention=None,
                beliefs=node.goals,
                detail=reason,
            )
    for goal in node.unretrieved:
        yield Failure(
            kind="no_skill",
            node=node.node,
            intention=None,
            beliefs=(goal,),
            detail=f"no skill could be retrieved for {goal}: none has a target "
            "that names it with :elements and :tests that match the state",
        )
    for candidate in node.candidates:
        for reason in candidate.reasons:
            yield _motion_failure(
                node, candidate.intention, candidate.motions, reason, searches
            )
        for down in candidate.down:
            child = table.get(down)
            if child is None or succeeded(child, table):
                continue
            yield Failure(
                kind="condition",
                node=node.node,
                intention=candidate.intention,
                beliefs=child.cause,
                detail=f"its conditions {' '.join(child.cause)} could not be "
                f"achieved (down subproblem {down})",
            )
            yield from _node_failures(child, table, searches, seen)
        for right in candidate.right:
            child = table.get(right)
            if child is not None:
                yield from _node_failures(child, table, searches, seen)


def _motion_failure(
    node: Node,
    intention: str,
    motions: tuple[int, ...],
    reason: str,
    searches: tuple[MotionSearch, ...],
) -> Failure:
    kind = "motion_limit" if reason == "motion-plan limit" else "motion"
    detail = reason
    number = motions[-1] if kind == "motion" and motions else None
    if number is not None:
        search = searches[number - 1]
        detail = (
            f"{reason}: the best set {' '.join(search.intentions)} ended after "
            f"{search.steps} state{'' if search.steps == 1 else 's'} without "
            f"{search.target} (motion plan {number})"
        )
    return Failure(
        kind=kind,
        node=node.node,
        intention=intention,
        beliefs=(),
        detail=detail,
        search=number,
    )
