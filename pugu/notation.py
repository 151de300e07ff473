"""Intentions and targets written as text: ``(move-to R1 O1)``.

The faces (the Python API, the command line, sweeps through them) read the
intentions and targets a user writes with these two functions; the engines
take the `Intention` and `Target` records of `pugu.mind.intentions` and
never parse text.

Entry points: `parse_intention`, `parse_target`, and `scenario_intention`,
which also checks the entities against a scenario's percepts.
"""

from __future__ import annotations

from pugu.applies import entity_problem
from pugu.errors import PugScenarioError
from pugu.kb.knowledge_base import KnowledgeBase, belief_pattern
from pugu.kb.load import Problem
from pugu.lang.build_terms import build_pattern
from pugu.lang.nearby import suggest
from pugu.lang.reader import read_text
from pugu.lang.sexpr import AtomKind, SAtom, SList
from pugu.mind.intentions import Intention, Target, ground_goal
from pugu.processing import initial_percepts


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
        skills = [s.name for s in kb.skills]
        raise PugScenarioError(
            f"unknown skill {names[0]!r}: expected one of {', '.join(skills)}"
            f"{suggest(names[0], skills)}"
        )
    if len(names) - 1 != len(skill.params):
        raise PugScenarioError(
            f"skill {skill.name} takes {len(skill.params)} entities, found "
            f"{len(names) - 1}"
        )
    return Intention(skill.name, tuple(names[1:]))


def scenario_intention(text: str, problem: Problem) -> Intention:
    """`parse_intention`, its entities checked against `problem`'s percepts.

    An entity no percept has, or one of a type the skill's ``:elements``
    cannot match with it, is an error with a near miss (`entity_problem`).
    """
    intention = parse_intention(text, problem.kb)
    skill = problem.kb.skill(intention.skill)
    problem_text = None
    if skill is not None:
        problem_text = entity_problem(skill, intention, initial_percepts(problem))
    if problem_text is not None:
        raise PugScenarioError(problem_text)
    return intention


def parse_target(text: str) -> Target:
    """``"(robot-oblique ^id (R1 O1))"`` (or a ``(not ...)``) as a `Target`."""
    forms = read_text(text, "<target>").forms
    if len(forms) != 1:
        raise PugScenarioError(
            f"bad target {text!r}: expected one pattern such as (robot-at ^id (R1 O1))"
        )
    return ground_goal(belief_pattern(build_pattern(forms[0], negatable=True)))
