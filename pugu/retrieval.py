"""Skill retrieval (paper 4.1): the intentions that could achieve a goal.

The task planner retrieves skills whose ``:target`` unifies with an
unsatisfied goal (a negated goal needs a negated target), binds the rest of
their parameters by matching their elements and tests against the state,
and turns their belief conditions, grounded, into the goals of a down
subproblem.

Entry point: `retrieve`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from dataclasses import replace

from pugu.kb.load import Problem
from pugu.kb.model import BeliefPattern, Rule, Skill
from pugu.lang.syntax import Value
from pugu.match import Scene, ground_ids, match_rule
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import State


def retrieve(
    problem: Problem, state: State, goal: Target, applicable: dict[str, Rule]
) -> Iterator[tuple[Intention, tuple[Target, ...]]]:
    """Intentions whose skill's target unifies with `goal`, and their conditions.

    A skill's ``:elements``, ``:binds`` and ``:tests`` must match the state
    (its belief conditions need not hold: they become a down subproblem).
    `applicable` keeps each skill's rule without its belief conditions.
    """
    scene = Scene(
        state.percepts, state.beliefs, problem.settings.satisfaction_threshold
    )
    for skill in problem.kb.skills_for(goal.key[0]):
        if skill.target.negated != goal.negated:
            continue
        env = unify(skill.target, goal.key[1])
        if env is None:
            continue
        matches = match_rule(_applicability(applicable, skill), scene, env)
        for intention, match in bound(skill, matches):
            yield intention, _conditions(skill, match)


def bound(
    skill: Skill, matches: Iterable[Mapping[str, Value]]
) -> Iterator[tuple[Intention, Mapping[str, Value]]]:
    """Each distinct intention of `skill` the matches bind every parameter of.

    With the match that first bound it (matches that leave a parameter
    unbound are skipped).
    """
    seen: set[Intention] = set()
    for match in matches:
        args = tuple(str(match.get(p, "")) for p in skill.params)
        intention = Intention(skill.name, args)
        if "" in args or intention in seen:
            continue
        seen.add(intention)
        yield intention, match


def unify(pattern: BeliefPattern, ids: tuple[str, ...]) -> dict[str, Value] | None:
    """A target pattern's variables bound to `ids`, or None where they clash."""
    if len(pattern.ids) != len(ids):
        return None
    env: dict[str, Value] = {}
    for slot, name in zip(pattern.ids, ids, strict=True):
        if slot.var is None:
            if slot.const != name:
                return None
        elif env.setdefault(slot.var, name) != name:
            return None
    return env


def _applicability(applicable: dict[str, Rule], skill: Skill) -> Rule:
    """The skill's rule without its belief conditions: elements, tests, binds."""
    rule = applicable.get(skill.name)
    if rule is None:
        kept = tuple(
            c for c in skill.rule.conditions if not isinstance(c, BeliefPattern)
        )
        rule = replace(skill.rule, conditions=kept)
        applicable[skill.name] = rule
    return rule


def _conditions(skill: Skill, env: Mapping[str, Value]) -> tuple[Target, ...]:
    targets: list[Target] = []
    for condition in skill.rule.conditions:
        if isinstance(condition, BeliefPattern):
            ids = ground_ids(condition.ids, env)
            if ids is not None:
                targets.append(Target((condition.predicate, ids), condition.negated))
    return tuple(targets)
