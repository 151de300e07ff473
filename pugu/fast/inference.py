"""The fast tier's belief closure: inference by generated code, one door.

`closure` gives what `pugu.inference.closure` (the reference) gives, with
the concepts' generated rules (`pugu.fast.compiled`): the simple strata
(which read no beliefs) first, fused into one call, then the other strata
in order, each to a fixpoint if recursive. Given the previous state of a
trajectory (`since`), a stratum none of whose inputs changed (the percept
attributes and beliefs its patterns read) keeps its beliefs from that state
instead of being matched again. It declines (`pugu.fast.decline.Decline`)
knowledge with a concept it has no code for, more beliefs than the limit,
and any fault in a rule; `pugu.inference.infer`, the door, then runs the
reference.
"""

from __future__ import annotations

from types import MappingProxyType

from pugu.fast.compiled import ConceptCode, compiled
from pugu.fast.decline import Decline, as_decline
from pugu.fast.kinds import FusedConcepts, Rows, Tables
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.strata import Stratum
from pugu.mind.beliefs import BeliefRow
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


def closure(
    kb: KnowledgeBase,
    percepts: Percepts,
    settings: Settings,
    since: State | None = None,
    changes: Changes | None = None,
) -> State:
    """The state of `percepts` with every belief the concepts support.

    Raises:
        Decline: where the reference must decide (and report any error).
    """
    try:
        return _closure(kb, percepts, settings, since, changes)
    except Decline:
        raise
    except Exception as error:
        raise as_decline(error) from error


def _closure(
    kb: KnowledgeBase,
    percepts: Percepts,
    settings: Settings,
    since: State | None,
    changes: Changes | None,
) -> State:
    code = compiled(kb)
    fused = code.fused
    if fused is None:
        raise Decline("a simple concept has no generated code")
    if since is None and len(kb.simple) == len(kb.concepts):
        return _all_simple(kb, percepts, settings, fused)
    if since is not None and changes is None:
        changes = percept_changes(since.percepts, percepts)
    run = _Run(percepts, settings, code.concepts)
    kept, simple, others = run.reuse(kb.strata, since, changes)
    if simple:  # first, together: they read no beliefs
        run.simple(kb, simple, fused)
    for stratum in others:  # in order, after the simple strata they read
        run.stratum(stratum)
    if run.total > settings.max_beliefs:
        raise Decline("more beliefs than max-beliefs")
    return State(percepts, Beliefs.of_tables(run.tables, kb.ordered | kept))


def _all_simple(
    kb: KnowledgeBase, percepts: Percepts, settings: Settings, fused: FusedConcepts
) -> State:
    """A fresh closure when every concept is simple: one call of the fused rules."""
    tables: Tables = {c.name: {} for c in kb.simple}
    found = fused(
        *_indexes(percepts),
        None,
        settings.satisfaction_threshold,
        tables,
        (True,) * len(kb.simple),
        settings.inference_threshold,
        settings.max_beliefs,
    )
    if found > settings.max_beliefs:  # the rules check only before inner loops
        raise Decline("more beliefs than max-beliefs")
    return State(percepts, Beliefs.of_tables(tables, kb.ordered))


class _Run:
    """One inference: the beliefs found so far, one table per predicate."""

    __slots__ = ("codes", "indexes", "settings", "tables", "total")

    def __init__(
        self, percepts: Percepts, settings: Settings, codes: tuple[ConceptCode, ...]
    ) -> None:
        self.settings = settings
        self.codes = codes
        self.tables: Tables = {}
        self.total = 0
        self.indexes = _indexes(percepts)

    def reuse(
        self,
        strata: tuple[Stratum, ...],
        since: State | None,
        changes: Changes | None,
    ) -> tuple[set[str], list[Stratum], list[Stratum]]:
        """Keep the beliefs of strata whose inputs did not change since `since`.

        Gives the predicates kept and the simple and other strata to run.
        """
        stale: set[str] = set()  # predicates computed afresh in this state
        reusable = since is not None and changes is not None
        kinds, attributes = changes if since is not None and changes else ((), ())
        previous = since.beliefs.tables.get if since is not None else None
        kept: set[str] = set()  # predicates whose tables the previous state gives
        simple: list[Stratum] = []
        others: list[Stratum] = []
        for stratum in strata:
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
                        self.tables[name] = table  # in key order; no rule writes it
                        self.total += len(table)
                if self.total > self.settings.max_beliefs:
                    raise Decline("more beliefs than max-beliefs")
                continue
            stale.update(stratum.names)
            (simple if stratum.simple else others).append(stratum)
        return kept, simple, others

    def simple(
        self, kb: KnowledgeBase, strata: list[Stratum], fused: FusedConcepts
    ) -> None:
        """Run the rules of simple strata: one pass each, no beliefs read."""
        tables, settings = self.tables, self.settings
        chosen = {concept.name for stratum in strata for concept in stratum.concepts}
        for name in chosen:
            if name not in tables:
                tables[name] = {}
        fill = tuple(concept.name in chosen for concept in kb.simple)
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
        code: ConceptCode,
        table: dict[tuple[str, ...], BeliefRow],
        beliefs: BeliefTables,
    ) -> bool:
        """Run one concept's generated rule into `table`; whether it changed."""
        if code is None:
            raise Decline("a concept has no generated code")
        settings = self.settings
        before = len(table)
        changed = code[0](
            *self.indexes,
            beliefs.get,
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
        while True:
            # Rules see the beliefs as the pass started, as the reference does.
            snapshot = Beliefs.snapshot(tables) if stratum.predicates else _NONE
            changed = False
            for concept in stratum.concepts:
                table = tables.setdefault(concept.name, {})
                code = self.codes[concept.rule.order]
                changed |= self._one(code, table, snapshot.tables)
                if self.total > settings.max_beliefs:
                    raise Decline("more beliefs than max-beliefs")
            if not (changed and stratum.recursive):
                return


def _indexes(percepts: Percepts) -> tuple[Rows, Rows]:
    """The percept indexes a generated rule starts with (`pugu.fast.rulegen`)."""
    return percepts.rows.get, percepts.tables.get
