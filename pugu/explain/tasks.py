"""Task-planner nodes rebuilt from a trace: why each exists, what was tried.

Each node has one ``expanded`` event; ``candidate`` events name the
intentions retrieved for its unsatisfied goals, in order, and ``failed`` and
``solved`` events with an intention close the latest candidate of that
intention at that node. A down subproblem exists because its parent's
latest candidate has conditions that do not hold (the candidate event's
``unmet``); a right subproblem because goals remain after the motion plan
just built (its candidate's latest ``motion_plan``). A motion plan belongs to
the latest candidate whose intention is its primary one, except that motion
plans reported right after a node's ``expanded`` event, before any other
task-node event, are the estimates utility-guided search makes to order the
node's candidates (a motion plan is reported once, when first simulated):
each belongs to the node's candidate with its primary intention, reported
later. A goal no candidate was retrieved for has no retrievable skill in
that state.

A ``forward`` event (schema version 2) marks the node where the planner fell
back on forward-chaining search, with the reason; each step of that search
is a node of role ``forward`` whose only candidate is an intention that
applies in the state (such nodes have no ``expanded`` event: the first event
about one makes it).

Utility-guided search in passes (schema version 2) is iterative deepening
over the motion-plan budget: each pass starts a new top node with a ``pass`` event
whose reason names its budget (``pass K: at most K motion plans``), then
that pass's nodes follow, numbered on from it, its forward-chaining steps
(one motion plan deeper each pass) among them as nodes whose parent is the
pass's top node. Node numbers grow through the trace, so the nodes of a pass
are those from its top node up to the next pass's. A trace of a single
depth-first search (the paper's, or one ordered by utility without passes)
has no ``pass`` event.

Entry points: `task_nodes`, `search_passes` and `last_pass`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field, replace

from pugu.trace.events import Event, MotionPlanned, TaskNode

FORWARD = "forward"
"""The role of a forward-chaining step, and the status of the event where the
fallback starts (schema version 2)."""

PASS = "pass"
"""The status of the event that starts a pass of utility-guided search."""

_BUDGET = re.compile(r"at most (\d+) motion plans?\b")


@dataclass(frozen=True, slots=True, kw_only=True)
class Pass:
    """One pass of utility-guided search, as its ``pass`` event reports it.

    `budget` is the most motion plans the pass allows (read from `reason`;
    pass K's is K if the reason does not say), and `first_search` the number
    its first motion search has, or would have, in trace order.
    """

    node: int  # the pass's top node
    reason: str
    budget: int
    first_search: int


@dataclass(frozen=True, slots=True, kw_only=True)
class Candidate:
    """An intention retrieved for a node's goal, and what became of it.

    `applies`: a forward step's intention (role ``forward``), tried because it
    applies in the node's state, not retrieved for one of its goals.
    """

    node: int
    intention: str
    goal: str | None
    conditions: tuple[str, ...]
    unmet: tuple[str, ...]  # conditions that did not hold: the down goals
    down: tuple[int, ...] = ()  # down subproblems it needed
    right: tuple[int, ...] = ()  # right subproblems after its motion plans
    applies: bool = False
    motions: tuple[int, ...] = ()  # motion searches (numbers) for it
    solved: bool = False
    reasons: tuple[str, ...] = ()  # failures reported for it


@dataclass(frozen=True, slots=True, kw_only=True)
class Node:
    """A (sub)problem of the search: why it exists and how it ended.

    `cause` holds the beliefs it exists for: the problem's goals (top), the
    unmet conditions of `for_intention` (down), or the goals left unmet by
    the motion plan of `for_intention` (right), or its goals (a ``forward``
    step of the forward-chaining search of node `parent`). `forward` holds
    the reasons the planner fell back on forward-chaining search at it.
    """

    node: int
    parent: int | None
    role: str
    goals: tuple[str, ...]
    unsatisfied: tuple[str, ...]
    cause: tuple[str, ...]
    for_intention: str | None
    after_motion: int | None  # the motion search a right subproblem follows
    candidates: tuple[Candidate, ...] = ()
    solved: bool = False
    reasons: tuple[str, ...] = ()  # node failures: loops, no candidate succeeded
    forward: tuple[str, ...] = ()  # why forward-chaining search started here

    @property
    def unretrieved(self) -> tuple[str, ...]:
        """Unsatisfied goals that no skill was retrieved for.

        None for a forward step, whose intention applies rather than being
        retrieved for a goal.
        """
        if self.role == FORWARD:
            return ()
        tried = {c.goal for c in self.candidates}
        return tuple(g for g in self.unsatisfied if g not in tried)


@dataclass
class _Walk:
    """What the walk over the events has seen so far."""

    nodes: dict[int, Node] = field(default_factory=dict)
    latest: dict[int, int] = field(default_factory=dict)  # node -> candidate index
    by_intention: dict[str, tuple[int, int]] = field(default_factory=dict)
    motions: int = 0
    last_motion: MotionPlanned | None = None
    expanded: int | None = None  # the node just expanded, until the next event
    estimates: dict[int, dict[str, list[int]]] = field(default_factory=dict)

    def candidate(self, node: int, index: int) -> Candidate:
        return self.nodes[node].candidates[index]

    def put(self, node: int, index: int, candidate: Candidate) -> None:
        owner = self.nodes[node]
        items = list(owner.candidates)
        items[index] = candidate
        self.nodes[node] = replace(owner, candidates=tuple(items))


def task_nodes(events: Iterable[Event]) -> tuple[Node, ...]:
    """Every task-planner node of the trace, by node number."""
    walk = _Walk()
    for event in events:
        if isinstance(event, MotionPlanned):
            walk.motions += 1
            walk.last_motion = event
            if walk.expanded is not None:
                ahead = walk.estimates.setdefault(walk.expanded, {})
                ahead.setdefault(event.primary, []).append(walk.motions)
                continue
            owner = walk.by_intention.get(event.primary)
            if owner is not None:
                old = walk.candidate(*owner)
                walk.put(*owner, replace(old, motions=(*old.motions, walk.motions)))
        elif isinstance(event, TaskNode):
            _node_event(walk, event)
            walk.expanded = event.node if event.status == "expanded" else None
    return tuple(walk.nodes[n] for n in sorted(walk.nodes))


def _node_event(walk: _Walk, event: TaskNode) -> None:
    if event.status == PASS:
        return  # the pass's top node is made by its expanded event, next
    if event.status == "expanded":
        _expanded(walk, event)
        return
    if event.role == FORWARD and event.node not in walk.nodes:
        walk.nodes[event.node] = Node(
            node=event.node,
            parent=event.parent,
            role=FORWARD,
            goals=event.goals,
            unsatisfied=event.unsatisfied,
            cause=event.goals,
            for_intention=None,
            after_motion=None,
        )
    node = walk.nodes.get(event.node)
    if node is not None and event.status == FORWARD:
        why = event.reason or "forward-chaining search"
        walk.nodes[event.node] = replace(node, forward=(*node.forward, why))
        return
    if node is None:
        return  # a trace cut off before this node's expansion: nothing to add to
    if event.status == "candidate" and event.intention is not None:
        walk.nodes[event.node] = replace(
            node,
            candidates=(
                *node.candidates,
                Candidate(
                    node=event.node,
                    intention=event.intention,
                    goal=event.goal,
                    conditions=event.conditions,
                    unmet=event.unmet,
                    applies=event.role == FORWARD,
                    motions=tuple(
                        walk.estimates.get(event.node, {}).pop(event.intention, ())
                    ),
                ),
            ),
        )
        index = len(node.candidates)
        walk.latest[event.node] = index
        walk.by_intention[event.intention] = (event.node, index)
    elif event.intention is None:
        _closed_node(walk, node, event)
    else:
        _closed_candidate(walk, node, event)


def _closed_node(walk: _Walk, node: Node, event: TaskNode) -> None:
    if event.status == "solved":
        walk.nodes[node.node] = replace(node, solved=True)
    elif event.reason is not None:
        walk.nodes[node.node] = replace(node, reasons=(*node.reasons, event.reason))


def _closed_candidate(walk: _Walk, node: Node, event: TaskNode) -> None:
    index = next(
        (
            i
            for i in range(len(node.candidates) - 1, -1, -1)
            if node.candidates[i].intention == event.intention
        ),
        None,
    )
    if index is None:
        return
    if event.status == "solved":
        walk.put(node.node, index, replace(node.candidates[index], solved=True))
        walk.nodes[node.node] = replace(walk.nodes[node.node], solved=True)
    elif event.reason is not None:
        old = node.candidates[index]
        walk.put(node.node, index, replace(old, reasons=(*old.reasons, event.reason)))


def _expanded(walk: _Walk, event: TaskNode) -> None:
    cause: tuple[str, ...] = event.goals
    for_intention: str | None = None
    after: int | None = None
    parent = walk.nodes.get(event.parent) if event.parent is not None else None
    index = walk.latest.get(event.parent) if event.parent is not None else None
    if parent is not None and index is not None:
        owner = parent.candidates[index]
        for_intention = owner.intention
        if event.role == "down":
            cause = owner.unmet
            walk.put(parent.node, index, replace(owner, down=(*owner.down, event.node)))
        elif event.role == "right":
            cause = event.unsatisfied
            after = owner.motions[-1] if owner.motions else walk.motions or None
            right = (*owner.right, event.node)
            walk.put(parent.node, index, replace(owner, right=right))
    walk.nodes[event.node] = Node(
        node=event.node,
        parent=event.parent,
        role=event.role,
        goals=event.goals,
        unsatisfied=event.unsatisfied,
        cause=cause,
        for_intention=for_intention,
        after_motion=after,
    )


def search_passes(events: Iterable[Event]) -> tuple[Pass, ...]:
    """The passes of a deepening search, in order; empty for a single search."""
    found: list[Pass] = []
    motions = 0
    for event in events:
        if isinstance(event, MotionPlanned):
            motions += 1
        elif isinstance(event, TaskNode) and event.status == PASS:
            reason = event.reason or f"pass {len(found) + 1}"
            match = _BUDGET.search(reason)
            found.append(
                Pass(
                    node=event.node,
                    reason=reason,
                    budget=int(match[1]) if match else len(found) + 1,
                    first_search=motions + 1,
                )
            )
    return tuple(found)


def last_pass(nodes: tuple[Node, ...], passes: tuple[Pass, ...]) -> tuple[Node, ...]:
    """The nodes of the last pass (from its top node on); all without passes."""
    if not passes:
        return nodes
    start = passes[-1].node
    return tuple(n for n in nodes if n.node >= start)
