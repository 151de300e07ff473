"""Matching rules against a state: the one matcher every engine shares.

Concepts, skills, motives and processes all match the same way (paper 3.1,
4.3, 4.4): ``:elements`` against percepts by type and attribute patterns (a
constant filters; an attribute the entity lacks means no match), then
``:conditions`` against beliefs, which must be satisfied (veracity at or above
the satisfaction threshold; ``(not X)`` has veracity 1 - v, an absent belief
0), then ``:binds`` in order, then ``:tests``. Each way the rule matches
yields one environment mapping variable names to values.

Entry points: `match_rule`, `ground_ids`, `pattern_veracity`.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping

from pugu.kb.model import BeliefPattern, Condition, EntityPattern, Rule, Slot
from pugu.lang.syntax import Value
from pugu.mind.beliefs import Belief, BeliefKey, Percept
from pugu.mind.beliefs import ground_ids as ground_ids  # re-exported for engines
from pugu.mind.semantics import negated as negation
from pugu.mind.semantics import satisfied
from pugu.mind.state import Beliefs, Percepts
from pugu.records import record

Env = dict[str, Value]


@record
class Scene:
    """What a rule matches against: percepts, beliefs and the threshold."""

    percepts: Percepts
    beliefs: Beliefs
    threshold: float


def match_rule(
    rule: Rule, scene: Scene, env: Mapping[str, Value] | None = None
) -> Iterator[Env]:
    """Every environment in which `rule` matches `scene`, starting from `env`."""
    patterns: tuple[Condition, ...] = (*rule.elements, *rule.conditions)
    for bound in _match_all(patterns, 0, scene, dict(env or {})):
        for name, evaluator in rule.binds:
            bound[name] = evaluator(bound, 0.0)
        if all(test(bound, 0.0) for test in rule.tests):
            yield bound


def _match_all(
    patterns: tuple[Condition, ...], index: int, scene: Scene, env: Env
) -> Iterator[Env]:
    if index == len(patterns):
        yield env
        return
    pattern = patterns[index]
    if isinstance(pattern, EntityPattern):
        extensions = _match_entity(pattern, scene.percepts, env)
    else:
        extensions = _match_belief(pattern, scene, env)
    for extended in extensions:
        yield from _match_all(patterns, index + 1, scene, extended)


def _candidates(
    pattern: EntityPattern, percepts: Percepts, env: Env
) -> tuple[Percept, ...]:
    ident = pattern.ident
    name = ident.const if ident.var is None else env.get(ident.var)
    if name is None:
        return percepts.of_kind(pattern.kind)
    found = percepts.get(pattern.kind, str(name)) if isinstance(name, str) else None
    return () if found is None else (found,)


def _match_entity(
    pattern: EntityPattern, percepts: Percepts, env: Env
) -> Iterator[Env]:
    for percept in _candidates(pattern, percepts, env):
        extended = _bind(pattern.ident, percept.ident, env)
        if extended is not None:
            extended = _bind_slots(pattern.slots, percept.table, extended)
        if extended is not None:
            yield extended


def _bind(slot: Slot, value: Value | None, env: Env) -> Env | None:
    """`env` extended so that `slot` holds `value`, or None if it cannot."""
    if value is None:
        return None
    if slot.var is None:
        return env if slot.const == value else None
    current = env.get(slot.var)
    if current is None:
        extended = dict(env)
        extended[slot.var] = value
        return extended
    return env if current == value else None


def _bind_slots(
    slots: tuple[Slot, ...], table: Mapping[str, Value], env: Env
) -> Env | None:
    extended: Env | None = env
    for slot in slots:
        if extended is None:
            return None
        extended = _bind(slot, table.get(slot.attr), extended)
    return extended


def _match_belief(pattern: BeliefPattern, scene: Scene, env: Env) -> Iterator[Env]:
    ids = ground_ids(pattern.ids, env)
    if pattern.negated:
        if ids is not None:
            veracity = scene.beliefs.veracity((pattern.predicate, ids))
            if satisfied(negation(veracity), scene.threshold):
                yield env
        return
    if ids is not None:
        found = scene.beliefs.get((pattern.predicate, ids))
        candidates: tuple[Belief, ...] = () if found is None else (found,)
    else:
        candidates = scene.beliefs.with_predicate(pattern.predicate)
    for belief in candidates:
        if satisfied(belief.veracity, scene.threshold) and len(belief.ids) == len(
            pattern.ids
        ):
            extended = _bind_ids(pattern.ids, belief.ids, env)
            if extended is not None:
                extended = _bind_slots(pattern.slots, belief.table, extended)
            if extended is not None:
                yield extended


def _bind_ids(slots: tuple[Slot, ...], ids: tuple[str, ...], env: Env) -> Env | None:
    extended: Env | None = env
    for slot, name in zip(slots, ids, strict=True):
        if extended is None:
            return None
        extended = _bind(slot, name, extended)
    return extended


def pattern_veracity(key: BeliefKey, negated: bool, beliefs: Beliefs) -> float:
    """The veracity of a ground belief pattern: v, or 1 - v when negated."""
    veracity = beliefs.veracity(key)
    return negation(veracity) if negated else veracity
