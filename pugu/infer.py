"""Belief inference (paper 4.4): the deductive closure of concepts over percepts.

Concepts are visited stratum by stratum (`pugu.kb.strata`): each match of a
concept's ``:elements`` and ``:conditions`` gives a belief whose veracity is
the ``:veracity`` expression clamped to [0, 1] (1 when the concept has none).
A belief is kept when its veracity exceeds the inference threshold. There is
one belief per key (predicate and ids): the highest veracity wins, and on a
tie the earlier rule in the knowledge file. A recursive stratum repeats until
nothing changes.

Entry point: `infer`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from pugu.errors import PugEvaluationError, PugResourceError
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import Concept
from pugu.lang.syntax import Value
from pugu.match import Env, Scene, ground_ids, match_rule
from pugu.mind.beliefs import Belief, BeliefKey
from pugu.mind.state import Beliefs, Percepts, State
from pugu.settings import Settings


def infer(kb: KnowledgeBase, percepts: Percepts, settings: Settings) -> State:
    """The state of `percepts` with every belief the concepts support."""
    found: dict[BeliefKey, Belief] = {}
    for stratum in kb.strata:
        while True:
            scene = Scene(percepts, Beliefs.of(found), settings.satisfaction_threshold)
            changed = _apply(stratum.concepts, scene, found, settings)
            if not (changed and stratum.recursive):
                break
    return State(percepts, Beliefs.of(found))


def _apply(
    concepts: Iterable[Concept],
    scene: Scene,
    found: dict[BeliefKey, Belief],
    settings: Settings,
) -> bool:
    changed = False
    for concept in concepts:
        for env in match_rule(concept.rule, scene):
            belief = _belief(concept, env)
            if belief is None or belief.veracity <= settings.inference_threshold:
                continue
            old = found.get(belief.key)
            if old is None or belief.veracity > old.veracity:
                found[belief.key] = belief
                changed = True
                if len(found) > settings.max_beliefs:
                    raise PugResourceError(
                        f"more than {settings.max_beliefs} beliefs in one state "
                        "(setting max-beliefs)",
                        concept.rule.span,
                    )
    return changed


def _belief(concept: Concept, env: Env) -> Belief | None:
    ids = ground_ids(concept.head.ids, env)
    if ids is None:
        return None
    veracity = 1.0 if concept.veracity is None else concept.veracity(env, 0.0)
    attrs: dict[str, Value] = {}
    for slot in concept.head.slots:
        value = env.get(slot.var) if slot.var is not None else slot.const
        if value is not None:
            attrs[slot.attr] = value
    return Belief.make(concept.name, ids, attrs, clamp_veracity(veracity, concept, env))


def clamp_veracity(value: Value | bool, concept: Concept, env: Env) -> float:
    """A veracity value as a float in [0, 1]; a symbol is an evaluation error."""
    if isinstance(value, str):
        raise PugEvaluationError(
            f"concept {concept.name} :veracity gave the symbol {value!r} with "
            f"bindings {_bindings(env)}: expected a number",
            concept.rule.span,
        )
    number = float(value)
    if math.isnan(number):
        raise PugEvaluationError(
            f"concept {concept.name} :veracity is NaN with bindings {_bindings(env)}",
            concept.rule.span,
        )
    return min(1.0, max(0.0, number))


def _bindings(env: Env) -> str:
    return "{" + ", ".join(f"?{k}={v!r}" for k, v in sorted(env.items())) + "}"
