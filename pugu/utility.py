"""Motives and utilities (paper 3.1, 4.2): scoring the states of a trajectory.

A maintenance motive adds its function's value on every state in which its
conditions match, whether or not its head belief was inferred. An
achievement motive adds its value once per belief per task plan, at the
first state where its conditions match and its function is non-zero, and
only for beliefs that are top-level goals; the set of beliefs already
achieved travels along the plan (rover-domain.md, section 0, item 3).

Each motive runs as its generated function (`pugu.kb.rulebody`);
``reference=True`` matches it with `pugu.match.match_rule` instead, and when
generated code fails the state is scored that way, which reports the error.

Entry point: `score_state`.
"""

from __future__ import annotations

from collections.abc import Set
from typing import NamedTuple

from pugu.errors import PugEvaluationError
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import GeneratedRule, Motive
from pugu.lang.syntax import MotiveKind, Value
from pugu.match import Env, Scene, ground_ids, match_rule
from pugu.mind.beliefs import BeliefKey, key_text
from pugu.mind.state import State


class UtilityEvent(NamedTuple):
    """A motive's contribution at one step of a trajectory."""

    step: int
    motive: str
    key: BeliefKey
    value: float
    kind: MotiveKind

    def to_json(self) -> dict[str, object]:
        """``{step, motive, belief, value, type}``."""
        return {
            "step": self.step,
            "motive": self.motive,
            "belief": key_text(self.key),
            "value": self.value,
            "type": self.kind.value,
        }


def score_state(
    kb: KnowledgeBase,
    state: State,
    step: int,
    threshold: float,
    goals: Set[BeliefKey],
    achieved: set[BeliefKey],
    *,
    reference: bool = False,
) -> list[UtilityEvent]:
    """The non-zero utilities of `state`; adds newly achieved goals to `achieved`."""
    scene = Scene(state.percepts, state.beliefs, threshold)
    scored: list[tuple[Motive, list[tuple[tuple[str, ...], float]]]] | None = None
    if not reference:
        indexes = scene.indexes()
        try:
            fused = kb.fused.motives.get()
            scored = _fused(kb, fused, indexes) if fused else None
            if scored is None:
                scored = []
                for motive in kb.motives:
                    found: list[tuple[tuple[str, ...], float]] = []
                    if motive.code is None:
                        found = _values(motive, scene, compiled=False)
                    else:
                        motive.code(*indexes, found.append)
                    scored.append((motive, found))
        except Exception:  # the reference path reports what went wrong
            scored = None
    if scored is None:
        scored = [(m, _values(m, scene, compiled=False)) for m in kb.motives]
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


def _fused(
    kb: KnowledgeBase, fused: GeneratedRule, indexes: tuple[object, ...]
) -> list[tuple[Motive, list[tuple[tuple[str, ...], float]]]]:
    """Every motive's values, by the motives' fused function."""
    found: list[list[tuple[tuple[str, ...], float]]] = [[] for _ in kb.motives]
    fused(*indexes, [group.append for group in found])
    return list(zip(kb.motives, found, strict=True))


def _values(
    motive: Motive, scene: Scene, compiled: bool
) -> list[tuple[tuple[str, ...], float]]:
    """Each match's head ids and non-zero value, in match order."""
    found: list[tuple[tuple[str, ...], float]] = []
    if compiled and motive.code is not None:
        motive.code(*scene.indexes(), found.append)
        return found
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
