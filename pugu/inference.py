"""Belief inference (paper 4.4): the deductive closure of concepts over percepts.

Concepts are visited stratum by stratum (`pugu.kb.strata`): each match of a
concept's ``:elements`` and ``:conditions`` gives a belief whose veracity is
the ``:veracity`` expression clamped to [0, 1] (1 when the concept has none).
A belief is kept when its veracity exceeds the inference threshold. There is
one belief per key (predicate and ids): the highest veracity wins, and on a
tie the earlier rule in the knowledge file. A recursive stratum repeats until
nothing changes.

Each concept runs as its generated function (`pugu.kb.rulebody`); the
concepts of the simple strata (which read no beliefs) run first, fused into
one function (`pugu.kb.fusion`), then the other strata in order. Given the
previous state of a trajectory (`since`), a stratum none of whose inputs
changed (the percept attributes and beliefs its patterns read) keeps its
beliefs from that state instead of being matched again. The reference path
(``reference=True``) matches every rule with `pugu.match.match_rule`; it also
reports every error, so when generated code fails, inference is replayed
there and raises the same located error it always has.

Entry points: `infer` (and `infer_compiled`, for tests).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from types import MappingProxyType

from pugu.errors import PugEvaluationError, PugResourceError
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import Concept, GeneratedRule
from pugu.kb.ruleruntime import Replay
from pugu.kb.strata import Stratum
from pugu.lang.syntax import Value
from pugu.match import Env, Scene, ground_ids, match_rule
from pugu.mind.beliefs import Belief, BeliefRow
from pugu.mind.state import (
    Beliefs,
    BeliefTables,
    Changes,
    Percepts,
    State,
    new_beliefs,
    percept_changes,
)
from pugu.settings import Settings

_NONE = new_beliefs(MappingProxyType({}))


def infer(
    kb: KnowledgeBase,
    percepts: Percepts,
    settings: Settings,
    *,
    since: State | None = None,
    changes: Changes | None = None,
    reference: bool = False,
) -> State:
    """The state of `percepts` with every belief the concepts support.

    `since` is the state before `percepts` in a trajectory, inferred by the
    same knowledge and settings; strata whose inputs did not change keep its
    beliefs. `changes` says what changed since then (`percept_changes` finds
    out when it is not given). `reference` runs the interpreted matcher
    instead of generated code; the two give identical states.
    """
    if not reference:
        try:
            return infer_compiled(kb, percepts, settings, since, changes)
        except Exception:  # the reference path reports what went wrong
            pass
    found = _closure_by_matching(kb, percepts, settings)
    return State(percepts, Beliefs.of_tables(found))


def infer_compiled(
    kb: KnowledgeBase,
    percepts: Percepts,
    settings: Settings,
    since: State | None = None,
    changes: Changes | None = None,
) -> State:
    """Inference with generated code; it raises where the reference would report.

    Exposed for the differential tests; engines call `infer`.
    """
    if (
        since is None
        and kb.fused.concepts is not None
        and len(kb.simple) == len(kb.concepts)
    ):
        return _all_simple(kb, percepts, settings, kb.fused.concepts)
    if since is not None and changes is None:
        changes = percept_changes(since.percepts, percepts)
    run = _Run(percepts, settings)
    stale: set[str] = set()  # predicates computed afresh in this state
    reusable = since is not None and changes is not None
    kinds, attributes = changes if since is not None and changes else ((), ())
    previous = since.beliefs.tables.get if since is not None else None
    tables = run.tables
    kept: set[str] = set()  # predicates whose tables the previous state gives
    limit = settings.max_beliefs
    simple: list[Stratum] = []
    others: list[Stratum] = []
    for stratum in kb.strata:
        if (
            reusable
            and stratum.kinds.isdisjoint(kinds)
            and stratum.attributes.isdisjoint(attributes)
            and stratum.predicates.isdisjoint(stale)
        ):
            assert previous is not None
            for name in stratum.names:  # the previous state's beliefs
                table = previous(name)
                if table:
                    kept.add(name)
                    tables[name] = table  # in key order; no rule writes it here
                    run.total += len(table)
            if run.total > limit:
                raise Replay
            continue
        stale.update(stratum.names)
        (simple if stratum.simple else others).append(stratum)
    if simple:  # first, together: they read no beliefs
        run.simple(kb, simple)
    for stratum in others:  # in order, after the simple strata they read
        run.stratum(stratum)
    if run.total > limit:
        raise Replay
    return State(percepts, Beliefs.of_tables(tables, kb.ordered | kept))


def _all_simple(
    kb: KnowledgeBase, percepts: Percepts, settings: Settings, fused: GeneratedRule
) -> State:
    """A fresh closure when every concept is simple: one call of the fused rules."""
    tables: dict[str, dict[tuple[str, ...], BeliefRow]] = {
        c.name: {} for c in kb.simple
    }
    found: int = fused(
        percepts.rows.get,
        percepts.tables.get,
        None,
        settings.satisfaction_threshold,
        tables,
        (True,) * len(kb.simple),
        settings.inference_threshold,
        settings.max_beliefs,
    )
    if found > settings.max_beliefs:  # the rules check only before inner loops
        raise Replay
    return State(percepts, Beliefs.of_tables(tables, kb.ordered))


class _Run:
    """One inference: the beliefs found so far, one table per predicate."""

    __slots__ = ("indexes", "percepts", "settings", "tables", "total")

    def __init__(self, percepts: Percepts, settings: Settings) -> None:
        self.percepts = percepts
        self.settings = settings
        self.tables: dict[str, dict[tuple[str, ...], BeliefRow]] = {}
        self.total = 0
        self.indexes = (percepts.rows.get, percepts.tables.get)

    def simple(self, kb: KnowledgeBase, strata: list[Stratum]) -> None:
        """Run the rules of simple strata: one pass each, no beliefs read."""
        tables, settings = self.tables, self.settings
        chosen = {concept.name for stratum in strata for concept in stratum.concepts}
        for name in chosen:
            if name not in tables:
                tables[name] = {}
        fill = tuple(concept.name in chosen for concept in kb.simple)
        fused = kb.fused.concepts
        if fused is None:
            for concept, run in zip(kb.simple, fill, strict=True):
                if run:
                    self._one(concept, tables[concept.name], None)
            return
        self.total += fused(
            *self.indexes,
            None,
            settings.satisfaction_threshold,
            tables,
            fill,
            settings.inference_threshold,
            settings.max_beliefs - self.total,
        )

    def _one(
        self,
        concept: Concept,
        table: dict[tuple[str, ...], BeliefRow],
        beliefs: object,
    ) -> bool:
        """Run one concept's generated rule into `table`; whether it changed."""
        settings = self.settings
        before = len(table)
        changed: bool = concept.code(  # type: ignore[misc]  # generated rules only
            *self.indexes,
            beliefs,
            settings.satisfaction_threshold,
            table,
            settings.inference_threshold,
            settings.max_beliefs - self.total,
        )
        self.total += len(table) - before
        return changed

    def stratum(self, stratum: Stratum) -> None:
        """Run a stratum's rules with snapshots, to a fixpoint if recursive."""
        settings, tables = self.settings, self.tables
        threshold = settings.satisfaction_threshold
        while True:
            # Rules see the beliefs as the pass started, as the reference does.
            snapshot = _snapshot(tables) if stratum.predicates else _NONE
            beliefs = snapshot.tables.get
            changed = False
            for concept in stratum.concepts:
                table = tables.setdefault(concept.name, {})
                if concept.code is None:
                    before = len(table)
                    scene = Scene(self.percepts, snapshot, threshold)
                    changed |= _apply((concept,), scene, tables, settings)
                    self.total += len(table) - before
                else:
                    changed |= self._one(concept, table, beliefs)
                if self.total > settings.max_beliefs:
                    raise Replay
            if not (changed and stratum.recursive):
                return


# ------------------------------------------------------------ reference path


def _snapshot(tables: BeliefTables) -> Beliefs:
    """The beliefs in `tables` now (the tables go on changing)."""
    return Beliefs.of_tables({name: dict(table) for name, table in tables.items()})


def _closure_by_matching(
    kb: KnowledgeBase, percepts: Percepts, settings: Settings
) -> dict[str, dict[tuple[str, ...], BeliefRow]]:
    found: dict[str, dict[tuple[str, ...], BeliefRow]] = {}
    for stratum in kb.strata:
        while True:
            scene = Scene(percepts, _snapshot(found), settings.satisfaction_threshold)
            changed = _apply(stratum.concepts, scene, found, settings)
            if not (changed and stratum.recursive):
                break
    return found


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
            if old is None or belief.veracity > old[2]:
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
    return min(1.0, max(0.0, number))


def _bindings(env: Env) -> str:
    return "{" + ", ".join(f"?{k}={v!r}" for k, v in sorted(env.items())) + "}"
