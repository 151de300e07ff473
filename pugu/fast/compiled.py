"""The generated code of one knowledge base, each part made when first asked for.

`compiled(kb)` gives the knowledge base's `Compiled`, kept in its `memo`:
the concepts' rules and texts (`pugu.fast.rulebody`), the simple strata's
concepts fused (`pugu.fast.fusion`), each skill's binder, and the
simulation loop (`pugu.fast.loop`). Writing code takes milliseconds that
loading knowledge need not pay for parts only some uses need, so nothing
is written until a door asks. A part that cannot be written (a rule shape
the generators leave out, a source too large for the compiler) is None,
and the door that needs it declines.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar, cast

from pugu.fast.fusion import concepts as fused_concepts
from pugu.fast.kinds import (
    ConceptRule,
    FusedConcepts,
    RuleText,
    SimulationLoop,
    SkillBinder,
)
from pugu.fast.loop import Texts, simulation_loop
from pugu.fast.rulebody import concept_code, motive_text, process_text, skill_code
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import Concept, Skill
from pugu.kb.strata import in_key_order

T = TypeVar("T")

ConceptCode = tuple[ConceptRule, RuleText] | None
"""A concept's generated rule and its text, or None where it has none."""


class Compiled:
    """The generated parts of one knowledge base, each made on first use."""

    __slots__ = ("_made", "kb")

    def __init__(self, kb: KnowledgeBase) -> None:
        self.kb = kb
        self._made: dict[object, object] = {}

    def _once(self, key: object, make: Callable[[], T]) -> T:
        if key not in self._made:
            self._made[key] = make()
        return cast(T, self._made[key])

    def concepts(self) -> tuple[ConceptCode, ...]:
        """Each concept's rule and text, in knowledge-file order."""
        return self._once("concepts", self._concepts)

    def _concepts(self) -> tuple[ConceptCode, ...]:
        names = [c.name for c in self.kb.concepts]
        return tuple(
            self._concept(c, names.count(c.name) == 1) for c in self.kb.concepts
        )

    def _concept(self, concept: Concept, single: bool) -> ConceptCode:
        kb = self.kb
        fresh = single and in_key_order(concept.head, concept.rule)
        made = concept_code(
            concept.head, concept.rule, concept.form, kb.library, kb.parameters, fresh
        )
        if made is None:
            return None
        code, text = made
        return cast(ConceptRule, code), text

    def fused(self) -> FusedConcepts | None:
        """The simple strata's concepts as one function (`pugu.fast.fusion`)."""
        return self._once("fused", self._fused)

    def _fused(self) -> FusedConcepts | None:
        codes, simple = self.concepts(), self.kb.simple
        texts = [_text(codes[c.rule.order]) for c in simple]
        span = simple[0].rule.span if simple else None
        return fused_concepts([c.name for c in simple], texts, span)

    def skill(self, skill: Skill) -> SkillBinder | None:
        """The skill's binder (`pugu.fast.rulebody.skill_code`), or None."""
        return self._once(("skill", skill.rule.order), lambda: self._skill(skill))

    def _skill(self, skill: Skill) -> SkillBinder | None:
        kb = self.kb
        made = skill_code(
            skill.target,
            skill.params,
            skill.rule,
            skill.form,
            kb.library,
            kb.parameters,
        )
        return None if made is None else cast(SkillBinder, made)

    def loop(self) -> SimulationLoop | None:
        """The simulation loop of the whole knowledge base, or None."""
        return self._once("loop", self._loop)

    def _loop(self) -> SimulationLoop | None:
        kb = self.kb
        texts = Texts(
            tuple(_text(code) for code in self.concepts()),
            tuple(
                motive_text(m.head, m.rule, m.form, kb.library, kb.parameters)
                for m in kb.motives
            ),
            tuple(
                process_text(p.rule, p.form, kb.library, kb.parameters)
                for p in kb.processes
            ),
        )
        return simulation_loop(kb.strata, kb.motives, kb.processes, texts)


def _text(code: ConceptCode) -> RuleText | None:
    return None if code is None else code[1]


def compiled(kb: KnowledgeBase) -> Compiled:
    """The knowledge base's generated code (made once, kept in `kb.memo`)."""
    found = kb.memo.get("fast")
    if not isinstance(found, Compiled):
        found = kb.memo["fast"] = Compiled(kb)
    return found
