"""The generated code of one knowledge base, each part made when first asked for.

`compiled(kb)` gives the knowledge base's `Compiled`, kept in its `memo`:
the concepts' rules and texts (`pugu.fast.rulebody`), the simple strata's
concepts fused (`pugu.fast.fusion`), each skill's binder, and the
simulation loop (`pugu.fast.loop`). Writing code takes milliseconds that
loading knowledge need not pay, so nothing is written until a door asks:
the concepts when the first closure is asked for, a skill's binder and the
loop when the first simulation needs them. A part that cannot be written
(a rule shape the generators leave out, a source too large for CPython's
compiler) is None, and the door that needs it declines: the reference runs
such knowledge, whose generated code alone would be too large.
"""

from __future__ import annotations

from typing import cast

from pugu.errors import PugResourceError
from pugu.fast.fusion import concepts as fused_concepts
from pugu.fast.kinds import (
    ConceptRule,
    FusedConcepts,
    RuleText,
    SimulationLoop,
    SkillBinder,
    Texts,
)
from pugu.fast.loop import simulation_loop
from pugu.fast.rulebody import concept_code, motive_text, process_text, skill_code
from pugu.fast.wide import Wide, over
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import Concept, Skill
from pugu.kb.strata import in_key_order

ConceptCode = tuple[ConceptRule, RuleText] | None
"""A concept's generated rule and its text, or None where it has none."""


class Compiled:
    """The generated parts of one knowledge base.

    The concepts' rules and their fusion (which every belief closure needs)
    are made with it; the skills' binders and the loop when first asked for.
    """

    __slots__ = ("_loops", "_skills", "concepts", "fused", "kb")

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        self.concepts: tuple[ConceptCode, ...] = tuple(
            self._concept(c) for c in kb.concepts
        )
        """Each concept's rule and text, in knowledge-file order."""
        self.fused: FusedConcepts | None = self._fused()
        """The simple strata's concepts as one function (`pugu.fast.fusion`)."""
        self._skills: dict[int, SkillBinder | None] = {}
        self._loops: dict[frozenset[str], SimulationLoop | None] = {}

    def _concept(self, concept: Concept) -> ConceptCode:
        kb = self.kb
        fresh = _fresh(kb, concept)
        try:
            made = concept_code(
                concept.head,
                concept.rule,
                concept.form,
                kb.library,
                kb.parameters,
                fresh,
            )
        except PugResourceError:  # too large for CPython's compiler
            return None
        if made is None:
            return None
        code, text = made
        return cast(ConceptRule, code), text

    def _fused(self) -> FusedConcepts | None:
        codes, simple = self.concepts, self.kb.simple
        texts = [_text(codes[c.rule.order]) for c in simple]
        span = simple[0].rule.span if simple else None
        return fused_concepts([c.name for c in simple], texts, span)

    def skill(self, skill: Skill) -> SkillBinder | None:
        """The skill's binder (`pugu.fast.rulebody.skill_code`), or None.

        None also for a PID skill (``:integral`` or ``:derivative`` gains),
        which the tier declines (`pugu.pid`, docs/language.md).
        """
        order = skill.rule.order
        if order not in self._skills:
            self._skills[order] = self._binder(skill)
        return self._skills[order]

    def _binder(self, skill: Skill) -> SkillBinder | None:
        if skill.pid:  # PID skills keep memory across cycles: the reference runs them
            return None
        kb = self.kb
        try:
            made = skill_code(
                skill.target,
                skill.params,
                skill.rule,
                skill.form,
                kb.library,
                kb.parameters,
            )
        except PugResourceError:  # too large for CPython's compiler
            return None
        return None if made is None else cast(SkillBinder, made)

    def loop(self, wide: frozenset[str] = frozenset()) -> SimulationLoop | None:
        """The simulation loop of the whole knowledge base, or None.

        With `wide`, the loop that runs the rules over those types on their
        columns (`pugu.fast.wide`), or None where some rule has no column text.
        """
        if wide not in self._loops:
            self._loops[wide] = self._made_loop(wide)
        return self._loops[wide]

    def _made_loop(self, wide: frozenset[str]) -> SimulationLoop | None:
        kb = self.kb
        texts = self._texts()
        columns = _wide(kb, wide) if wide else None
        return simulation_loop(kb.strata, kb.motives, kb.processes, texts, columns)

    def _texts(self) -> Texts:
        kb = self.kb
        return Texts(
            tuple(_text(code) for code in self.concepts),
            tuple(
                motive_text(m.head, m.rule, m.form, kb.library, kb.parameters)
                for m in kb.motives
            ),
            tuple(
                process_text(p.rule, p.form, kb.library, kb.parameters)
                for p in kb.processes
            ),
        )


def _fresh(kb: KnowledgeBase, concept: Concept) -> bool:
    """Whether `concept` is its predicate's only rule and derives each key once."""
    rules = len(kb.by_concept.get(concept.name, ()))  # an index: no scan
    return rules == 1 and in_key_order(concept.head, concept.rule)


def _wide(kb: KnowledgeBase, kinds: frozenset[str]) -> Wide:
    """The column texts of every rule over `kinds` (the others' are None)."""
    from pugu.fast.columnbodies import (  # written for wide scenes only
        Writing,
        concept_columns,
        motive_columns,
        process_columns,
    )
    from pugu.fast.columnmath import NAMES, math_functions  # numpy: wide scenes only

    writing = Writing(kb.library, kb.parameters, kinds)
    concepts: list[RuleText | None] = []
    predicates: dict[str, str] = {}
    for concept in kb.concepts:
        kind = over(concept.rule, kinds)
        made = None
        if kind is not None and _fresh(kb, concept):
            made = concept_columns(concept.head, concept.rule, concept.form, writing)
            predicates[concept.name] = kind
        concepts.append(made)
    motives = [
        motive_columns(m.head, m.rule, m.form, writing)
        if over(m.rule, kinds) is not None
        else None
        for m in kb.motives
    ]
    processes = [
        process_columns(p.rule, p.form, writing)
        if over(p.rule, kinds) is not None
        else None
        for p in kb.processes
    ]
    functions = kb.memo.get("math functions")
    if not isinstance(functions, dict):
        functions = kb.memo["math functions"] = math_functions()  # checked once
    namespace = {**NAMES, **functions}
    return Wide(kinds, Texts(concepts, motives, processes), namespace, predicates)


def _text(code: ConceptCode) -> RuleText | None:
    return None if code is None else code[1]


def compiled(kb: KnowledgeBase) -> Compiled:
    """The knowledge base's generated code (made once, kept in `kb.memo`)."""
    found = kb.memo.get("fast")
    if not isinstance(found, Compiled):
        found = kb.memo["fast"] = Compiled(kb)
    return found
