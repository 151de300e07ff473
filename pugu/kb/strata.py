"""Strata: the order in which inference visits concepts.

A concept depends on the concepts named in its ``:conditions``. Concepts in
one strongly connected component of that graph (a recursive group) are
inferred together to a fixpoint; components are visited dependencies first,
so a ``(not X)`` condition is only tested once every rule for ``X`` has run.
The checker rejects a cycle that passes through ``not``, which would make
this order meaningless. Among independent components, file order decides.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from pugu.kb.model import BeliefPattern, Concept


@dataclass(frozen=True, slots=True)
class Stratum:
    """Concepts inferred together; `recursive` when they depend on each other."""

    concepts: tuple[Concept, ...]
    recursive: bool


def dependencies(concepts: Sequence[Concept]) -> dict[str, set[str]]:
    """For each concept name, the concept names its rules' conditions use."""
    names = {c.name for c in concepts}
    graph: dict[str, set[str]] = {name: set() for name in names}
    for concept in concepts:
        for condition in concept.rule.conditions:
            if isinstance(condition, BeliefPattern) and condition.predicate in names:
                graph[concept.name].add(condition.predicate)
    return graph


def components(graph: Mapping[str, set[str]], order: Sequence[str]) -> list[list[str]]:
    """Strongly connected components of `graph` (iterative Tarjan), any order."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    for root in order:
        if root in index:
            continue
        work = [(root, iter(sorted(graph[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph[child]))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                group: list[str] = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    group.append(member)
                    if member == node:
                        break
                found.append(group)
    return found


def stratify(concepts: Sequence[Concept]) -> tuple[Stratum, ...]:
    """The concepts grouped into strata, dependencies first, then file order."""
    first: dict[str, int] = {}
    for concept in concepts:
        first.setdefault(concept.name, concept.rule.order)
    graph = dependencies(concepts)
    order = sorted(first, key=first.__getitem__)
    groups = components(graph, order)
    done: set[str] = set()
    strata: list[Stratum] = []
    pending = sorted(groups, key=lambda g: min(first[n] for n in g))
    while pending:
        ready = next(
            g for g in pending if all(d in done or d in g for n in g for d in graph[n])
        )
        pending.remove(ready)
        members = set(ready)
        recursive = len(ready) > 1 or any(n in graph[n] for n in ready)
        chosen = tuple(c for c in concepts if c.name in members)
        strata.append(Stratum(chosen, recursive))
        done |= members
    return tuple(strata)
