"""The kinds of generated code, typed: what each generated function takes and gives.

Every generated function starts with the state's indexes (`INDEX`:
``_Rget``, ``_Iget``, ``_Tget``, ``_th``; see `pugu.fast.rulegen`). The
protocols below say what follows for each kind, so that mypy checks every
call the fast tier makes into generated code. `RuleText` is a rule's source
kept for fusing; `LoopArgs` is everything the simulation loop starts from.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping, Sequence, Set
from typing import Any, Protocol

from pugu.mind.beliefs import BeliefKey, BeliefRow
from pugu.mind.intentions import Intention
from pugu.mind.state import Changes, Percepts, State
from pugu.mind.steps import Caps, Found, Step
from pugu.records import record

Rows = Callable[..., Any]
"""``_Rget(kind, ())``: a type's percept rows ``(ident, table)``, sorted by id."""

Tables = dict[str, dict[tuple[str, ...], BeliefRow]]
"""Belief tables by predicate: ids to belief row."""


class ConceptRule(Protocol):
    """One concept: its beliefs merged into its table; whether the table changed."""

    def __call__(
        self,
        rows: Rows,
        tables: Rows,
        beliefs: Rows | None,
        threshold: float,
        table: dict[tuple[str, ...], BeliefRow],
        inference_threshold: float,
        budget: int,
    ) -> bool:
        """Run the rule into `table`."""
        ...


class FusedConcepts(Protocol):
    """The simple strata's concepts in one call; the number of new beliefs."""

    def __call__(
        self,
        rows: Rows,
        tables: Rows,
        beliefs: Rows | None,
        threshold: float,
        found: Tables,
        fill: tuple[bool, ...],
        inference_threshold: float,
        budget: int,
    ) -> int:
        """Run the chosen rules into `found`."""
        ...


class SkillRule(Protocol):
    """A skill bound to an intention's entities: its first match, or None."""

    def __call__(
        self, rows: Rows, tables: Rows, beliefs: Rows, threshold: float
    ) -> Found | None:
        """The mismatch and controls of the first match, or None."""
        ...


class SkillBinder(Protocol):
    """A skill's generated binder: its rule for the entities given."""

    def __call__(self, *args: str) -> SkillRule:
        """The rule with the skill's parameters bound to `args`."""
        ...


Infer = Callable[[Percepts, State, Changes], State]
"""The next state's beliefs, for knowledge the loop does not infer inline."""


@record
class LoopArgs:
    """What one run of the simulation loop (`pugu.fast.loop`) starts from."""

    state: State
    index: int
    limit: int
    target: BeliefKey
    negated: bool
    goals: Set[BeliefKey]
    done: set[BeliefKey]  # updated as cycles are yielded
    record: bool
    skills: Sequence[tuple[Intention, SkillRule]]
    caps: Caps
    threshold: float
    inference_threshold: float
    max_beliefs: int
    infer: Infer
    lookups: Lookups = None


Lookups = Mapping[str, frozenset[tuple[str, ...]] | None] | None
"""The beliefs a run's skills and target may look up, by predicate (None: any).

A loop over wide types gives the skills, for a predicate with beliefs from
columns, a table of these keys alone (`pugu.fast.columns.BeliefColumns.subset`).
"""


class SimulationLoop(Protocol):
    """The generated loop: ``(step, next state)`` per cycle, None at the end."""

    def __call__(self, args: LoopArgs) -> Iterator[tuple[Step, State | None]]:
        """Every cycle from `args.state`."""
        ...


@record
class RuleText:
    """A generated rule's source, kept so that rules can be fused into one function.

    `lines` are its body, indented inside the function and starting with the
    block a failed match leaves (a one-pass loop, or an ``if`` on the rows
    it needs when no failure must leave it from outside its loops);
    `namespace` holds the generated names the lines use
    (`pugu.fast.ruletext.fuse`).
    """

    prologue: tuple[str, ...]
    lines: tuple[str, ...]
    namespace: Mapping[str, object]


Generated = Callable[..., Any]
"""A function just made from generated source, before it is given its kind."""


@record
class Texts:
    """The rules' generated texts, by their order in the knowledge file."""

    concepts: Sequence[RuleText | None]
    motives: Sequence[RuleText | None]
    processes: Sequence[RuleText | None]
