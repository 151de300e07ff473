"""``--why STRUCTURE``: an explanation narrowed to one intention or belief.

The structure is written as in the knowledge language, ``(avoid-on-left R1
O1)`` or ``(approaching ^id (R1 O1))``; spacing does not matter and the
outer parentheses may be left out. What is kept: the ranked plans whose
motion plans use or reach it; the motion searches whose primary intention
or target it is (whole), or the repair attempts that added it or repaired
it as a source; the task nodes with it as a goal or cause, or the
candidates that are it, serve it or need it; the failures that name it.
For a search in passes, each of which plans its motion plans anew,
the motion searches kept are those of the last pass (whose nodes are shown)
and those of the ranked plans kept.
"""

from __future__ import annotations

import re
from dataclasses import replace

from pugu.explain.answers import Explanation, RankedPlan
from pugu.explain.motions import MotionSearch, Repair
from pugu.explain.tasks import Node

_TOKEN = re.compile(r"[()]|[^\s()]+")


def canonical(text: str) -> str:
    """`text` spaced as pugu writes structures: ``(a ^id (b c))``."""
    out = ""
    previous = "("
    for token in _TOKEN.findall(text):
        glue = token == ")" or previous == "("
        out += token if glue else f" {token}"
        previous = token
    return out if out.startswith("(") else f"({out})"


def about(explanation: Explanation, subject: str) -> Explanation | None:
    """The parts of `explanation` that mention `subject`; None when none do."""
    name = canonical(subject)
    plans = tuple(p for p in explanation.plans if _plan_mentions(p, name))
    ranks = {p.rank for p in plans}
    first = explanation.passes[-1].first_search if explanation.passes else 1
    used = {m.search for p in plans for m in p.motions}
    searches = tuple(
        kept
        for search in explanation.searches
        if search.number >= first or search.number in used
        if (kept := _search_about(search, name)) is not None
    )
    nodes = tuple(
        node_kept
        for node in explanation.nodes
        if (node_kept := _node_about(node, name)) is not None
    )
    failures = tuple(
        f for f in explanation.failures if name == f.intention or name in f.beliefs
    )
    if not (plans or searches or nodes or failures):
        return None
    return replace(
        explanation,
        subject=name,
        plans=plans,
        comparisons=tuple(
            c for c in explanation.comparisons if {c.winner, c.loser} & ranks
        ),
        searches=searches,
        nodes=nodes,
        failures=failures,
    )


def _plan_mentions(plan: RankedPlan, name: str) -> bool:
    return any(
        name in m.intentions
        or name == m.target
        or name in m.achieved
        or any(s.belief == name for s in m.negative)
        for m in plan.motions
    )


def _repair_mentions(repair: Repair, name: str) -> bool:
    return repair.source == name or any(name in a.added for a in repair.alternatives)


def _search_about(search: MotionSearch, name: str) -> MotionSearch | None:
    if name in (search.primary, search.target):
        return search
    additions = tuple(a for a in search.additions if a.intention == name)
    wanted = {a.repair for a in additions}
    repairs = tuple(
        r for r in search.repairs if r.number in wanted or _repair_mentions(r, name)
    )
    remaining = tuple(s for s in search.remaining if s.belief == name)
    if not (repairs or additions or remaining):
        return None
    return replace(search, repairs=repairs, additions=additions, remaining=remaining)


def _node_about(node: Node, name: str) -> Node | None:
    if name in node.goals or name in node.cause or name == node.for_intention:
        return node
    candidates = tuple(
        c
        for c in node.candidates
        if name in (c.intention, c.goal) or name in c.conditions
    )
    return replace(node, candidates=candidates) if candidates else None
