"""An independent STRIPS model of the discrete task-planning benchmarks (issue 19).

Each discrete problem shipped in ``pugu/domains/blocks`` and
``pugu/domains/gripper`` is written here again, by hand, as a STRIPS problem:
the same objects, initial facts and goals, but nothing read from pugu's
parse. `solve` finds an optimal plan breadth first; `replay` checks a pugu
plan (its motion plans' primary intentions) against the model, action by
action, and that the goals hold at the end.

The blocks world is the move model: ``move(x, from, to)`` moves a clear block
off ``from`` onto ``to``, a clear block or the table (always clear, so the
model has no ``clear`` fact for it). The gripper task is the competition's:
``move(from, to)``, ``pick(ball, room, gripper)``, ``drop(ball, room,
gripper)``. The blocks world with a hand (``pugu/domains/blocks-hand``) is
in `benchmarks.strips_hand`; its problems are in this module's table.

Entry points: `PROBLEMS`, `solve`, `replay`, `facts_of_beliefs`.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from itertools import permutations

from benchmarks import strips_hand

Fact = tuple[str, ...]
State = frozenset[Fact]
TABLE = "T"


@dataclass(frozen=True, slots=True)
class Action:
    """A ground STRIPS action."""

    name: str
    args: tuple[str, ...]
    pre: frozenset[Fact]
    add: frozenset[Fact]
    delete: frozenset[Fact]

    def text(self) -> str:
        """The action as ``(name arg ...)``."""
        return "(" + " ".join((self.name, *self.args)) + ")"

    def apply(self, state: State) -> State:
        """The state after this action (its preconditions are not checked)."""
        return (state - self.delete) | self.add


@dataclass(frozen=True, slots=True)
class StripsProblem:
    """A discrete problem: its domain's name, actions, initial facts and goals."""

    name: str
    domain: str
    actions: tuple[Action, ...]
    init: State
    goals: frozenset[Fact]


def blocks_actions(blocks: Sequence[str]) -> tuple[Action, ...]:
    """Every ``move(x, from, to)`` over `blocks` and the table."""
    supports = (*blocks, TABLE)
    actions: list[Action] = []
    for x in blocks:
        for source, dest in permutations([s for s in supports if s != x], 2):
            pre: set[Fact] = {("on", x, source), ("clear", x)}
            add: set[Fact] = {("on", x, dest)}
            delete: set[Fact] = {("on", x, source)}
            if dest != TABLE:
                pre.add(("clear", dest))
                delete.add(("clear", dest))
            if source != TABLE:
                add.add(("clear", source))
            actions.append(
                Action(
                    "move",
                    (x, source, dest),
                    frozenset(pre),
                    frozenset(add),
                    frozenset(delete),
                )
            )
    return tuple(actions)


def blocks_problem(
    name: str, blocks: str, below: dict[str, str], goals: Iterable[str]
) -> StripsProblem:
    """A blocks problem: `below` gives each block's support; goal "AB" is A on B."""
    covered = set(below.values())
    init: set[Fact] = {("on", b, s) for b, s in below.items()}
    init |= {("clear", b) for b in blocks if b not in covered}
    return StripsProblem(
        name,
        "blocks",
        blocks_actions(list(blocks)),
        frozenset(init),
        frozenset(("on", g[0], g[1]) for g in goals),
    )


def gripper_actions(
    rooms: Sequence[str], balls: Sequence[str], grippers: Sequence[str]
) -> tuple[Action, ...]:
    """Every ``move``, ``pick`` and ``drop`` of the gripper task."""
    actions = [
        Action(
            "move",
            (a, b),
            frozenset({("at-robby", a)}),
            frozenset({("at-robby", b)}),
            frozenset({("at-robby", a)}),
        )
        for a, b in permutations(rooms, 2)
    ]
    for ball in balls:
        for room in rooms:
            for gripper in grippers:
                at, held = ("at", ball, room), ("carry", ball, gripper)
                free = ("free", gripper)
                robby = ("at-robby", room)
                args = (ball, room, gripper)
                actions.append(
                    Action(
                        "pick",
                        args,
                        frozenset({at, robby, free}),
                        frozenset({held}),
                        frozenset({at, free}),
                    )
                )
                actions.append(
                    Action(
                        "drop",
                        args,
                        frozenset({held, robby}),
                        frozenset({at, free}),
                        frozenset({held}),
                    )
                )
    return tuple(actions)


def gripper_problem(name: str, balls: int) -> StripsProblem:
    """Carry `balls` balls from room RA to room RB with grippers L and R."""
    names = [f"B{i}" for i in range(1, balls + 1)]
    init: set[Fact] = {("at-robby", "RA"), ("free", "L"), ("free", "R")}
    init |= {("at", b, "RA") for b in names}
    return StripsProblem(
        name,
        "gripper",
        gripper_actions(("RA", "RB"), names, ("L", "R")),
        frozenset(init),
        frozenset(("at", b, "RB") for b in names),
    )


def _problems() -> dict[str, StripsProblem]:
    table = [
        blocks_problem(
            "blocks/sussman", "ABC", {"A": "T", "B": "T", "C": "A"}, ["AB", "BC"]
        ),
        blocks_problem(
            "blocks/reverse-3", "ABC", {"A": "B", "B": "C", "C": "T"}, ["CB", "BA"]
        ),
        blocks_problem(
            "blocks/reverse-4",
            "ABCD",
            {"A": "B", "B": "C", "C": "D", "D": "T"},
            ["DC", "CB", "BA"],
        ),
        blocks_problem(
            "blocks/towers-5",
            "ABCDE",
            {"A": "T", "B": "A", "C": "B", "D": "T", "E": "D"},
            ["CD", "DA", "AE"],
        ),
        blocks_problem(
            "blocks/pairs-6",
            "ABCDEF",
            {"A": "T", "B": "A", "C": "T", "D": "C", "E": "T", "F": "E"},
            ["AB", "CD", "EF"],
        ),
        blocks_problem(
            "blocks/reverse-6",
            "ABCDEF",
            {"A": "B", "B": "C", "C": "D", "D": "E", "E": "F", "F": "T"},
            ["FE", "ED", "DC", "CB", "BA"],
        ),
        gripper_problem("gripper/two-balls", 2),
        gripper_problem("gripper/three-balls", 3),
        gripper_problem("gripper/four-balls", 4),
        *strips_hand.hand_problems(),
    ]
    return {p.name: p for p in table}


PROBLEMS: dict[str, StripsProblem] = _problems()
"""Every discrete benchmark problem, by its shipped name."""


def solve(problem: StripsProblem) -> list[Action] | None:
    """An optimal (shortest) plan, breadth first; None when there is none."""
    start = problem.init
    parents: dict[State, tuple[State, Action] | None] = {start: None}
    frontier: deque[State] = deque([start])
    while frontier:
        state = frontier.popleft()
        if problem.goals <= state:
            return _path(parents, state)
        for action in problem.actions:
            if action.pre <= state:
                after = action.apply(state)
                if after not in parents:
                    parents[after] = (state, action)
                    frontier.append(after)
    return None


def _path(
    parents: dict[State, tuple[State, Action] | None], end: State
) -> list[Action]:
    steps: list[Action] = []
    link = parents[end]
    while link is not None:
        state, action = link
        steps.append(action)
        link = parents[state]
    return steps[::-1]


@dataclass(frozen=True, slots=True)
class Replay:
    """What replaying a plan in the STRIPS model found."""

    valid: bool  # every action applicable and the goals hold at the end
    steps: int  # actions replayed before the end or the first failure
    reason: str | None  # why it is not valid


Intention = tuple[str, tuple[str, ...]]
"""A pugu intention as its skill's name and arguments."""


def _blocks_action(state: State, skill: str, args: tuple[str, ...]) -> Fact | None:
    """The blocks ``move`` a pugu intention performs in `state`."""
    if skill == "move-onto" and len(args) == 2:
        block, dest = args
        source = [f[2] for f in state if f[:2] == ("on", block)]
        return ("move", block, source[0], dest) if len(source) == 1 else None
    if skill == "clear-off" and len(args) == 3:
        below, block, table = args
        return ("move", block, below, table)
    return None


def _gripper_action(state: State, skill: str, args: tuple[str, ...]) -> Fact | None:
    """The gripper action a pugu intention performs in `state`."""
    if skill == "move" and len(args) == 1:
        here = [f[1] for f in state if f[0] == "at-robby"]
        return ("move", here[0], args[0]) if len(here) == 1 else None
    if skill in ("pick", "drop") and len(args) == 3:
        return (skill, *args)
    return None


MAPPINGS: dict[str, Callable[[State, str, tuple[str, ...]], Fact | None]] = {
    "blocks": _blocks_action,
    "gripper": _gripper_action,
    "blocks-hand": strips_hand.hand_action,
}
"""Each domain's map from a pugu intention (in a state) to a STRIPS action."""


def replay(problem: StripsProblem, intentions: Sequence[Intention]) -> Replay:
    """Replay pugu intentions in the model: each applicable, goals met at the end."""
    by_key = {(a.name, *a.args): a for a in problem.actions}
    state = problem.init
    for index, (skill, args) in enumerate(intentions):
        key = MAPPINGS[problem.domain](state, skill, args)
        action = by_key.get(key) if key else None
        label = "(" + " ".join((skill, *args)) + ")"
        if action is None:
            return Replay(False, index, f"step {index + 1}: {label} is no action")
        missing = sorted(action.pre - state)
        if missing:
            return Replay(
                False, index, f"step {index + 1}: {action.text()} lacks {missing}"
            )
        state = action.apply(state)
    unmet = sorted(problem.goals - state)
    if unmet:
        return Replay(False, len(intentions), f"goals unmet at the end: {unmet}")
    return Replay(True, len(intentions), None)


def final_state(problem: StripsProblem, intentions: Sequence[Intention]) -> State:
    """The state after the intentions' applicable prefix."""
    by_key = {(a.name, *a.args): a for a in problem.actions}
    state = problem.init
    for skill, args in intentions:
        key = MAPPINGS[problem.domain](state, skill, args)
        action = by_key.get(key) if key else None
        if action is None or not action.pre <= state:
            break
        state = action.apply(state)
    return state


def facts_of_beliefs(problem: StripsProblem, keys: Iterable[Fact]) -> State:
    """The model's facts among satisfied pugu beliefs, given as flat tuples.

    Beliefs of predicates the model lacks (``covered``, ``busy``) are left
    out, and so is the blocks table's ``clear``: the model's table is always
    clear.
    """
    predicates = {f[0] for f in problem.init | problem.goals}
    for action in problem.actions:
        predicates |= {f[0] for f in action.pre | action.add}
    return frozenset(k for k in keys if k[0] in predicates and k != ("clear", TABLE))
