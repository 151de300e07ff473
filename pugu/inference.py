"""Belief inference (paper 4.4): the deductive closure of concepts over percepts.

Concepts are visited stratum by stratum (`pugu.kb.strata`): each match of a
concept's ``:elements`` and ``:conditions`` gives a belief whose veracity is
the ``:veracity`` expression clamped to [0, 1] (1 when the concept has none).
A belief is kept when its veracity exceeds the inference threshold. There is
one belief per key (predicate and ids): the highest veracity wins, and on a
tie the earlier rule in the knowledge file. A recursive stratum repeats until
nothing changes. Rules see the beliefs as each pass started.

`closure` is the reference: every rule matched by `pugu.match.match_rule`,
every error reported where it arises. `infer` is the door to the fast tier:
it asks `pugu.fast.inference.closure` (generated code, reusing the strata of
the previous state whose inputs did not change) and runs `closure` where the
fast tier declines; the two give identical states.

Entry points: `infer`, `closure`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

from pugu.errors import PugEvaluationError, PugResourceError
from pugu.fast import inference as fast
from pugu.fast.decline import Decline
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import Concept
from pugu.lang.syntax import Value
from pugu.match import Env, Scene, ground_ids, match_rule
from pugu.mind.beliefs import Belief, BeliefRow
from pugu.mind.semantics import clamped, replaces
from pugu.mind.state import Beliefs, Changes, Percepts, State
from pugu.settings import Settings


def infer(
    kb: KnowledgeBase,
    percepts: Percepts,
    settings: Settings,
    *,
    since: State | None = None,
    changes: Changes | None = None,
) -> State:
    """The state of `percepts` with every belief the concepts support.

    `since` is the state before `percepts` in a trajectory, inferred by the
    same knowledge and settings; the fast tier keeps its beliefs for strata
    whose inputs did not change. `changes` says what changed since then
    (`pugu.mind.state.percept_changes` finds out when it is not given).
    """
    try:
        return fast.closure(kb, percepts, settings, since, changes)
    except Decline:
        return closure(kb, percepts, settings)


def closure(kb: KnowledgeBase, percepts: Percepts, settings: Settings) -> State:
    """The reference closure: every concept matched by `pugu.match.match_rule`.

    Raises:
        PugEvaluationError: for a veracity that is a symbol or NaN, and any
            error of a rule's expressions, at the rule.
        PugResourceError: for more beliefs than the setting max-beliefs.
    """
    found: dict[str, dict[tuple[str, ...], BeliefRow]] = {}
    for stratum in kb.strata:
        while True:
            beliefs = Beliefs.snapshot(found)
            scene = Scene(percepts, beliefs, settings.satisfaction_threshold)
            changed = _apply(stratum.concepts, scene, found, settings)
            if not (changed and stratum.recursive):
                break
    return State(percepts, Beliefs.of_tables(found))


def _apply(
    concepts: Iterable[Concept],
    scene: Scene,
    found: dict[str, dict[tuple[str, ...], BeliefRow]],
    settings: Settings,
) -> bool:
    """Match `concepts` into `found` (tables by predicate); whether it changed."""
    changed = False
    for concept in concepts:
        table = found.setdefault(concept.name, {})
        for env in match_rule(concept.rule, scene):
            belief = _belief(concept, env)
            if belief is None or belief.veracity <= settings.inference_threshold:
                continue
            old = table.get(belief.ids)
            if old is None or replaces(belief.veracity, old[2]):
                table[belief.ids] = belief.row()
                changed = True
                if old is None and sum(map(len, found.values())) > settings.max_beliefs:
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
    return clamped(number)


def _bindings(env: Env) -> str:
    return "{" + ", ".join(f"?{k}={v!r}" for k, v in sorted(env.items())) + "}"
