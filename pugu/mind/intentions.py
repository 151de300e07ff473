"""Intentions (paper 3.2): instances of skills bound to particular entities.

An intention names a skill and its arguments, ``(move-to R1 O1)``, and
nothing else: numeric attributes vary along a trajectory and are not part
of it. `Target` is a ground belief pattern: the belief an intention aims at
(possibly negated), or a goal. These are records only: reading them from
text is a face's job (`pugu.notation`).
"""

from __future__ import annotations

from pugu.errors import PugDefinitionError, PugScenarioError
from pugu.kb.model import BeliefPattern, Skill
from pugu.mind.beliefs import BeliefKey, ground_ids, key_text
from pugu.records import record


@record(order=True)
class Intention:
    """A skill applied to entities: ``(move-to R1 O1)``."""

    skill: str
    args: tuple[str, ...]

    def text(self) -> str:
        """``(move-to R1 O1)``."""
        return f"({' '.join((self.skill, *self.args))})"

    def __str__(self) -> str:
        return self.text()


@record(order=True)
class Target:
    """A ground belief pattern: a key, possibly negated."""

    key: BeliefKey
    negated: bool = False

    def text(self) -> str:
        """``(robot-at ^id (R1 O1))`` or ``(not (approaching ^id (R1 O1)))``."""
        text = key_text(self.key)
        return f"(not {text})" if self.negated else text

    def __str__(self) -> str:
        return self.text()


def bind_skill(skill: Skill, args: tuple[str, ...]) -> dict[str, str]:
    """The skill's parameters bound to `args`."""
    return dict(zip(skill.params, args, strict=True))


def target_of(skill: Skill, args: tuple[str, ...]) -> Target:
    """The ground target of `skill` applied to `args`."""
    ids = ground_ids(skill.target.ids, bind_skill(skill, args))
    if ids is None:
        raise PugDefinitionError(
            f"skill {skill.name}: its :target uses a variable that is not one of its "
            "parameters (W214 of pugu check): expected target ids bound by the head",
            skill.target.span,
            "W214",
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
