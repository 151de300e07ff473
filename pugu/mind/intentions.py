"""Intentions (paper 3.2): instances of skills bound to particular entities.

An intention names a skill and its arguments, ``(move-to R1 O1)``, and
nothing else: numeric attributes vary along a trajectory and are not part
of it. `Target` is a ground belief pattern: the belief an intention aims at
(possibly negated), or a goal.
"""

from __future__ import annotations

from dataclasses import dataclass

from pugu.errors import PugDefinitionError, PugScenarioError
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import BeliefPattern, Skill
from pugu.lang.reader import read_text
from pugu.lang.sexpr import AtomKind, SAtom, SList
from pugu.match import ground_ids
from pugu.mind.beliefs import BeliefKey, key_text


@dataclass(frozen=True, slots=True, order=True)
class Intention:
    """A skill applied to entities: ``(move-to R1 O1)``."""

    skill: str
    args: tuple[str, ...]

    def text(self) -> str:
        """``(move-to R1 O1)``."""
        return f"({' '.join((self.skill, *self.args))})"


@dataclass(frozen=True, slots=True, order=True)
class Target:
    """A ground belief pattern: a key, possibly negated."""

    key: BeliefKey
    negated: bool = False

    def text(self) -> str:
        """``(robot-at ^id (R1 O1))`` or ``(not (approaching ^id (R1 O1)))``."""
        text = key_text(self.key)
        return f"(not {text})" if self.negated else text


def bind_skill(skill: Skill, args: tuple[str, ...]) -> dict[str, str]:
    """The skill's parameters bound to `args`."""
    return dict(zip(skill.params, args, strict=True))


def target_of(skill: Skill, args: tuple[str, ...]) -> Target:
    """The ground target of `skill` applied to `args`."""
    ids = ground_ids(skill.target.ids, bind_skill(skill, args))
    if ids is None:
        raise PugDefinitionError(
            f"skill {skill.name}: its :target uses a variable that is not one of its "
            "parameters: expected target ids bound by the head",
            skill.target.span,
        )
    return Target((skill.target.predicate, ids), skill.target.negated)


def ground_goal(pattern: BeliefPattern) -> Target:
    """A goal pattern with constant ids as a `Target`."""
    ids = ground_ids(pattern.ids, {})
    if ids is None:
        raise PugScenarioError(
            f"goal {pattern.text} has a variable id: expected entity names",
            pattern.span,
        )
    return Target((pattern.predicate, ids), pattern.negated)


def parse_intention(text: str, kb: KnowledgeBase) -> Intention:
    """``"(move-to R1 O1)"`` as an intention of a known skill, arity checked."""
    forms = read_text(text, "<intention>").forms
    form = forms[0] if len(forms) == 1 else None
    if (
        not isinstance(form, SList)
        or not form.items
        or not all(
            isinstance(item, SAtom) and item.kind is AtomKind.SYMBOL
            for item in form.items
        )
    ):
        raise PugScenarioError(
            f"bad intention {text!r}: expected (SKILL ENTITY ...) such as "
            "(move-to R1 O1)"
        )
    names = [item.text for item in form.items if isinstance(item, SAtom)]
    skill = kb.skill(names[0])
    if skill is None:
        known = ", ".join(s.name for s in kb.skills)
        raise PugScenarioError(f"unknown skill {names[0]!r}: expected one of {known}")
    if len(names) - 1 != len(skill.params):
        raise PugScenarioError(
            f"skill {skill.name} takes {len(skill.params)} entities, found "
            f"{len(names) - 1}"
        )
    return Intention(skill.name, tuple(names[1:]))


def parse_target(text: str) -> Target:
    """``"(robot-oblique ^id (R1 O1))"`` (or a ``(not ...)``) as a `Target`."""
    from pugu.kb.knowledge_base import belief_pattern
    from pugu.lang.build_terms import build_pattern

    forms = read_text(text, "<target>").forms
    if len(forms) != 1:
        raise PugScenarioError(
            f"bad target {text!r}: expected one pattern such as (robot-at ^id (R1 O1))"
        )
    return ground_goal(belief_pattern(build_pattern(forms[0], negatable=True)))
