"""The STRIPS model of the blocks world with a hand (issue 19).

The four operators of the textbook blocks world, for the scenarios shipped
in ``pugu/domains/blocks-hand``: ``pick-up(x)`` a clear block from the table
with the empty hand, ``put-down(x)`` the held block on the table,
``stack(x, y)`` the held block on a clear block, ``unstack(x, y)`` a clear
block from the block it is on. Facts: ``(on x y)``, with ``y`` a block or
the table ``T`` (so no ``ontable``), ``(clear x)`` for blocks, ``(holding
x)`` and ``(hand-empty H)``, named as pugu's concepts are. Written by hand,
nothing read from pugu's parse.

`benchmarks.strips` puts these problems in its table and `hand_action` in
its replay mappings. This module imports `benchmarks.strips` (whose table
imports this one) only inside its functions, so either may be imported
first.

Entry points: `hand_problems`, `hand_action`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from itertools import permutations
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from benchmarks.strips import Action, Fact, State, StripsProblem

HAND = "H"
TABLE = "T"
EMPTY: Fact = ("hand-empty", HAND)


def _action(
    name: str,
    args: tuple[str, ...],
    pre: Iterable[Fact],
    add: Iterable[Fact],
    delete: Iterable[Fact],
) -> Action:
    from benchmarks.strips import Action

    return Action(name, args, frozenset(pre), frozenset(add), frozenset(delete))


def hand_actions(blocks: Sequence[str]) -> tuple[Action, ...]:
    """Every ``pick-up``, ``put-down``, ``stack`` and ``unstack`` over `blocks`."""
    actions: list[Action] = []
    for x in blocks:
        on_table, clear, held = ("on", x, TABLE), ("clear", x), ("holding", x)
        actions.append(
            _action(
                "pick-up",
                (x,),
                {on_table, clear, EMPTY},
                {held},
                {on_table, clear, EMPTY},
            )
        )
        actions.append(
            _action("put-down", (x,), {held}, {on_table, clear, EMPTY}, {held})
        )
    for x, y in permutations(blocks, 2):
        on, clear_x, clear_y, held = (
            ("on", x, y),
            ("clear", x),
            ("clear", y),
            ("holding", x),
        )
        actions.append(
            _action(
                "stack",
                (x, y),
                {held, clear_y},
                {on, clear_x, EMPTY},
                {held, clear_y},
            )
        )
        actions.append(
            _action(
                "unstack",
                (x, y),
                {on, clear_x, EMPTY},
                {held, clear_y},
                {on, clear_x, EMPTY},
            )
        )
    return tuple(actions)


def hand_problem(
    name: str, blocks: str, below: dict[str, str], goals: Iterable[str]
) -> StripsProblem:
    """A problem, the hand empty: `below` gives each block's support; "AB" is A on B."""
    from benchmarks.strips import StripsProblem

    covered = set(below.values())
    init: set[Fact] = {("on", b, s) for b, s in below.items()} | {EMPTY}
    init |= {("clear", b) for b in blocks if b not in covered}
    return StripsProblem(
        name,
        "blocks-hand",
        hand_actions(list(blocks)),
        frozenset(init),
        frozenset(("on", g[0], g[1]) for g in goals),
    )


def hand_problems() -> list[StripsProblem]:
    """The problems of ``pugu/domains/blocks-hand``, by shipped name."""
    return [
        hand_problem(
            "blocks-hand/sussman",
            "ABC",
            {"A": TABLE, "B": TABLE, "C": "A"},
            ["AB", "BC"],
        ),
        hand_problem(
            "blocks-hand/reverse-3",
            "ABC",
            {"A": "B", "B": "C", "C": TABLE},
            ["CB", "BA"],
        ),
        hand_problem(
            "blocks-hand/reverse-4",
            "ABCD",
            {"A": "B", "B": "C", "C": "D", "D": TABLE},
            ["DC", "CB", "BA"],
        ),
    ]


def hand_action(state: State, skill: str, args: tuple[str, ...]) -> Fact | None:
    """The hand model's action a pugu intention performs (`state` unused).

    ``unstack-off`` (clear the block below) and ``put-away`` (empty the hand)
    are pugu's second names for ``unstack`` and ``put-down``, one skill per
    target.
    """
    del state
    if skill == "pick-up" and len(args) == 1:
        return (skill, *args)
    if skill == "put-down" and len(args) in (1, 2):  # (put-down ?a ?t): the table
        return (skill, args[0])
    if skill in ("stack", "unstack") and len(args) == 2:
        return (skill, *args)
    if skill == "unstack-off" and len(args) == 2:
        below, block = args
        return ("unstack", block, below)
    if skill == "put-away" and len(args) == 2:
        return ("put-down", args[1])
    return None
