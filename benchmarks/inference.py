"""Inference scaling: belief closure on scenes of 10 to 10,000 objects.

On each scene (`benchmarks.scenes`) pugu's `infer` (generated rules) is
timed against the hand-written closure of the same six concepts
(`benchmarks.by_hand.beliefs`, a key tuple and an attribute dictionary per
belief: the old baseline), against the tuned one
(`benchmarks.by_hand_world.closure`, one ``(veracity, value)`` tuple per
belief in its predicate's table), and against pugu's reference matcher
(`pugu.inference.closure`, the reference path) up to 1,000 objects;
all of them are first checked to give the same beliefs, value for value.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

from benchmarks import by_hand, by_hand_world
from benchmarks.scenes import rover_problem, scene
from benchmarks.timing import Timing, compare
from pugu.inference import closure, infer
from pugu.kb.load import Problem
from pugu.mind.state import Percepts, State

SIZES = (10, 100, 1_000, 10_000)
REFERENCE_UP_TO = 1_000
"""The interpreted matcher is timed on scenes up to this size only."""


def ours(problem: Problem, percepts: Percepts) -> State:
    """Pugu's closure with generated rules."""
    return infer(problem.kb, percepts, problem.settings)


def reference(problem: Problem, percepts: Percepts) -> State:
    """Pugu's closure with every rule interpreted by `pugu.match.match_rule`."""
    return closure(problem.kb, percepts, problem.settings)


def as_table(state: State) -> by_hand.Beliefs:
    """Pugu's beliefs in the hand-written closure's form."""
    return {b.key: (b.veracity, dict(b.attrs)) for b in state.beliefs}


@dataclass(frozen=True, slots=True)
class Row:
    """One scene size's figures."""

    objects: int
    beliefs: int
    timing: Timing


def check(problem: Problem, percepts: Percepts, with_reference: bool) -> int:
    """Assert that every closure gives the same beliefs; how many there are."""
    mine = as_table(ours(problem, percepts))
    hand = by_hand.beliefs(by_hand.World.of(percepts))
    assert mine == hand, "pugu and the hand-written closure differ"
    assert list(mine) == sorted(hand), "pugu's beliefs are not sorted by key"
    tuned = by_hand_world.closure(by_hand_world.World.of(percepts))
    assert by_hand_world.as_beliefs(tuned) == mine, "pugu and the tuned closure differ"
    if with_reference:
        assert as_table(reference(problem, percepts)) == mine
    return len(mine)


def run(sizes: tuple[int, ...] = SIZES, rounds: int = 7) -> list[Row]:
    """Check and time every size."""
    problem = rover_problem()
    rows: list[Row] = []
    for size in sizes:
        percepts = scene(size)
        world = by_hand.World.of(percepts)
        tuned = by_hand_world.World.of(percepts)
        slow = size <= REFERENCE_UP_TO
        count = check(problem, percepts, slow)
        contenders: list[tuple[str, Callable[[], object]]] = [
            ("by hand", partial(by_hand.beliefs, world)),
            ("pugu", partial(ours, problem, percepts)),
            ("tuples", partial(by_hand_world.closure, tuned)),
        ]
        if slow:
            contenders.append(("reference", partial(reference, problem, percepts)))
        rows.append(Row(size, count, compare(contenders, rounds=rounds)))
    return rows
