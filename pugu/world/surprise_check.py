"""Surprises checked against a scenario before a run (an error, exit 2).

Surprises are taken in cycle order (in the order given within a cycle): an
``add`` makes its id known from then on, a ``remove`` forgets it. A
``move``, ``set`` or ``remove`` must name an entity that is known at its
cycle, and a ``set`` an attribute that entity has (a percept's attribute or
a control its type declares); the message names the surprise, what was
expected and, for a near miss, what was probably meant. Each world then says
which surprises it can make happen (`refusal`).
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Sequence

from pugu.errors import PugError
from pugu.kb.load import Problem
from pugu.lang.syntax import Value
from pugu.processing import initial_percepts
from pugu.world.surprise import Surprise

CIRCLE: dict[str, Value] = {
    "type": "obstacle",
    "radius": 0.0,
    "distance": 0.0,
    "angle": 0.0,
}
"""The attributes an ``add`` gives a new obstacle in the built-in world."""


def check_surprises(problem: Problem, surprises: Sequence[Surprise]) -> None:
    """Raise a `PugError` for the first surprise the scenario cannot take."""
    known = {p.ident: dict(p.attrs) for p in initial_percepts(problem).items}
    for surprise in sorted(surprises, key=lambda s: s.cycle):
        ident = surprise.ident
        if surprise.action == "add":
            known.setdefault(ident, {}).update(CIRCLE)
            continue
        if ident not in known:
            raise PugError(
                f"surprise {surprise.text()} names {ident}, which is not in scenario "
                f"{problem.name} at cycle {surprise.cycle}: expected one of "
                f"{_listed(known)}{_suggest(ident, known)}"
            )
        if surprise.action == "remove":
            del known[ident]
        elif surprise.action == "set":
            _check_set(surprise, known[ident])


def _check_set(surprise: Surprise, attrs: dict[str, Value]) -> None:
    """A set names an attribute the entity has, with a value of its kind."""
    attr = surprise.attr or ""
    names = set(attrs) - {"id"}
    if attr not in attrs:
        raise PugError(
            f"surprise {surprise.text()} sets ^{attr} of {surprise.ident}, which "
            f"has no ^{attr}: expected one of {_listed(names, '^')}"
            f"{_suggest(attr, names, '^')}"
        )
    old, new = attrs[attr], surprise.value
    if isinstance(old, str) != isinstance(new, str):
        kind = "a symbol" if isinstance(old, str) else "a number"
        raise PugError(
            f"surprise {surprise.text()} sets ^{attr} of {surprise.ident} to "
            f"{new!r}: expected {kind}, as ^{attr} is now {old!r}"
        )


def _suggest(name: str, candidates: Iterable[str], sigil: str = "") -> str:
    """`` (did you mean X?)`` for the closest candidate that is close enough."""
    close = difflib.get_close_matches(name, sorted(candidates), n=1, cutoff=0.5)
    return f" (did you mean {sigil}{close[0]}?)" if close else ""


def _listed(names: Iterable[str], sigil: str = "") -> str:
    shown = sorted(names)
    more = f" and {len(shown) - 12} more" if len(shown) > 12 else ""
    return ", ".join(sigil + n for n in shown[:12]) + more


def refusal(world: str, problem: Problem, surprise: Surprise) -> str | None:
    """Why `world` cannot make `surprise` happen in `problem`, or None if it can."""
    if world == "knowledge":
        if surprise.action == "add":
            return (
                "the knowledge world does not make new entities: its entities are "
                "the scenario's; add the entity to :percepts and change it with "
                "set:ID:ATTR=VALUE@N, or run in --world builtin"
            )
        if surprise.action == "move" and not _has(problem, surprise.ident, "x"):
            return (
                f"move sets ^x and ^y, and {surprise.ident} has no ^x: expected "
                "set:ID:ATTR=VALUE@N for its own attributes"
            )
        return None
    if world == "irsim" and surprise.action in ("set", "remove"):
        return (
            "ir-sim runs add and move surprises only: expected --world builtin or "
            "knowledge for set and remove"
        )
    if surprise.action == "set" and surprise.attr in ("distance", "angle"):
        return (
            f"the {world} world places entities in its frame: expected "
            f"move:{surprise.ident}:x,y@N to change where it is"
        )
    robot = any(
        p.kind == "robot" and p.ident == surprise.ident for p in problem.percepts
    )
    if surprise.action in ("remove", "move") and robot:
        return f"the {world} world cannot {surprise.action} its robot"
    return None


def _has(problem: Problem, ident: str, attr: str) -> bool:
    return any(
        p.ident == ident and any(a == attr for a, _ in p.attrs)
        for p in problem.percepts
    )


def check_world_surprises(
    world: str, problem: Problem, surprises: Sequence[Surprise]
) -> None:
    """`check_surprises`, then each surprise against what `world` can do."""
    check_surprises(problem, surprises)
    for surprise in surprises:
        reason = refusal(world, problem, surprise)
        if reason is not None:
            raise PugError(f"surprise {surprise.text()}: {reason}")
