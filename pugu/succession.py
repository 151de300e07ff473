"""Belief inference along a trajectory, for concepts that read percepts only.

When every stratum of the knowledge is simple (no concept reads a belief),
each state of a simulation is inferred by the fused concepts
(`pugu.kb.fusion.concepts`) in one call. The beliefs of a stratum whose
inputs (the percept types and attributes its patterns read) did not change
since the previous state are taken from it as they are: its tables are
never changed once they belong to a state. The result is the state
`pugu.infer.infer` gives, belief for belief and in the same order; any
exception means the caller must use `pugu.infer` (which reports errors).

Entry point: `Succession`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import GeneratedRule
from pugu.kb.rulegen import Replay
from pugu.mind.beliefs import BELIEF_KIT, Belief, BeliefKey
from pugu.mind.state import Beliefs, Changes, Percepts, State
from pugu.settings import Settings

Tables = dict[str, dict[BeliefKey, Belief]]
"""Beliefs by predicate, each table by key."""


@dataclass(frozen=True, slots=True)
class _Plan:
    """Which predicates keep the previous state's beliefs, for one set of changes."""

    kept: tuple[bool, ...]  # for each predicate of `Succession.order`
    fill: tuple[bool, ...]  # for each fused concept: run it


@dataclass(slots=True)
class Succession:
    """Successive states of one trajectory inferred by the fused concepts."""

    concepts: GeneratedRule
    settings: Settings
    strata: tuple[tuple[str, ...], ...]  # each stratum's predicates
    readers: dict[object, int]  # input -> the strata reading it, one bit each
    names: tuple[str, ...]  # the predicate of each fused concept
    order: tuple[tuple[str, bool], ...]  # predicates sorted; whether in key order
    every: tuple[bool, ...]  # run every fused concept
    plans: dict[int, _Plan] = field(default_factory=dict)  # by stale strata
    last: tuple[State, Tables] | None = None

    @staticmethod
    def of(kb: KnowledgeBase, settings: Settings) -> Succession | None:
        """The prepared inference, or None unless every stratum is simple."""
        fused = kb.fused.concepts
        if fused is None or not all(s.simple for s in kb.strata):
            return None
        readers: dict[object, int] = {}
        for index, stratum in enumerate(kb.strata):
            for item in (*stratum.kinds, *stratum.attributes):
                readers[item] = readers.get(item, 0) | 1 << index
        names = sorted({n for s in kb.strata for n in s.names})
        return Succession(
            fused,
            settings,
            tuple(tuple(sorted(s.names)) for s in kb.strata),
            readers,
            tuple(c.name for c in kb.simple),
            tuple((name, name in kb.ordered) for name in names),
            tuple(True for _ in kb.simple),
        )

    def next(self, state: State, percepts: Percepts, changes: Changes) -> State:
        """The state after `state` with `percepts`, which differ as `changes` say."""
        tables, fill, reused = self._tables(state, changes)
        limit = self.settings.max_beliefs
        if reused > limit:
            raise Replay  # `pugu.infer` reports it
        self.concepts(
            percepts.rows.get,
            percepts.tables.get,
            None,
            None,
            self.settings.satisfaction_threshold,
            tables,
            fill,
            self.settings.inference_threshold,
            limit - reused,
            BELIEF_KIT,
        )
        following = State(percepts, Beliefs.in_order(tables, self.order))
        self.last = (following, tables)
        return following

    def _tables(
        self, state: State, changes: Changes
    ) -> tuple[Tables, tuple[bool, ...], int]:
        """Fresh tables, or the previous state's where a stratum's inputs held.

        Also which fused concepts to run and how many beliefs were reused.
        """
        last = self.last
        tables: Tables = {}
        if last is None or last[0] is not state:
            for name, _ in self.order:
                tables[name] = {}
            return tables, self.every, 0
        previous = last[1]
        stale = 0
        readers = self.readers.get
        for items in changes:
            for item in items:
                stale |= readers(item, 0)
        plan = self.plans.get(stale) or self._plan(stale)
        reused = 0
        for (name, _), kept in zip(self.order, plan.kept, strict=True):
            if kept:
                table = tables[name] = previous[name]
                reused += len(table)
            else:
                tables[name] = {}
        return tables, plan.fill, reused

    def _plan(self, stale: int) -> _Plan:
        """What to keep when the strata in the bit set `stale` must be run."""
        kept = {
            name
            for index, names in enumerate(self.strata)
            if not stale >> index & 1
            for name in names
        }
        plan = _Plan(
            tuple(name in kept for name, _ in self.order),
            tuple(name not in kept for name in self.names),
        )
        self.plans[stale] = plan
        return plan
