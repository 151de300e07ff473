"""Motives and utilities (paper 3.1, 4.2): scoring the states of a trajectory.

A maintenance motive adds its function's value on every state in which its
conditions match, whether or not its head belief was inferred. An
achievement motive adds its value once per belief per task plan, at the
first state where its conditions match and its function is non-zero, and
only for beliefs that are top-level goals; the set of beliefs already
achieved travels along the plan (rover-domain.md, section 0, item 3).

Each motive is matched by `pugu.match.match_rule`; a simulation that the
fast tier runs scores its states in the generated loop instead
(`pugu.fast.loop`), with the same results.

Entry point: `score_state`.
"""

from __future__ import annotations

from collections.abc import Set

from pugu.errors import PugEvaluationError
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import Motive
from pugu.lang.syntax import MotiveKind, Value
from pugu.match import Env, Scene, ground_ids, match_rule
from pugu.mind.beliefs import BeliefKey
from pugu.mind.state import State
from pugu.mind.steps import UtilityEvent as UtilityEvent  # engines use it here


def score_state(
    kb: KnowledgeBase,
    state: State,
    step: int,
    threshold: float,
    goals: Set[BeliefKey],
    achieved: set[BeliefKey],
) -> list[UtilityEvent]:
    """The non-zero utilities of `state`; adds newly achieved goals to `achieved`."""
    scene = Scene(state.percepts, state.beliefs, threshold)
    scored = [(m, _values(m, scene)) for m in kb.motives]
    events: list[UtilityEvent] = []
    for motive, values in scored:
        for ids, value in values:
            key = (motive.head.predicate, ids)
            if motive.kind is MotiveKind.ACHIEVEMENT:
                if key not in goals or key in achieved:
                    continue
                achieved.add(key)
            events.append(UtilityEvent(step, motive.name, key, value, motive.kind))
    return events


def _values(motive: Motive, scene: Scene) -> list[tuple[tuple[str, ...], float]]:
    """Each match's head ids and non-zero value, in match order."""
    found: list[tuple[tuple[str, ...], float]] = []
    for env in match_rule(motive.rule, scene):
        key = _head_key(motive, env)
        if key is None:
            continue
        value = _number(motive, env)
        if value != 0.0:
            found.append((key[1], value))
    return found


def _head_key(motive: Motive, env: Env) -> BeliefKey | None:
    ids = ground_ids(motive.head.ids, env)
    return None if ids is None else (motive.head.predicate, ids)


def _number(motive: Motive, env: Env) -> float:
    value: Value | bool = motive.function(env, 0.0)
    if isinstance(value, str):
        raise PugEvaluationError(
            f"motive {motive.name} :function gave the symbol {value!r}: expected a "
            "number",
            motive.rule.span,
        )
    return float(value)
