"""Whether an intention can apply: its entities, and what fails in a state.

An intention names entities for its skill's parameters. `entity_problem`
says what is wrong with them before anything runs: a name no percept has,
or a percept of a type the skill's ``:elements`` cannot match with it there
(a percept's type never changes, so such an intention can never apply).
`why_not` says why an intention does not apply in a state: the first of its
skill's ``:elements`` and ``:conditions`` that matches nothing with the
patterns before it, or its ``:tests``; a mental simulation that ends with no
change (`pugu.simulation.Ending.STILL`) names it.

Entry points: `entity_problem`, `why_not`, `first_failure`, `why_still`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import BeliefPattern, Condition, Rule, Skill
from pugu.lang.nearby import suggest_all
from pugu.lang.span import Span
from pugu.lang.syntax import Value
from pugu.match import Scene, match_rule
from pugu.mind.intentions import Intention, bind_skill
from pugu.mind.state import Percepts, State


def entity_problem(
    skill: Skill, intention: Intention, percepts: Percepts
) -> str | None:
    """What is wrong with the entities `intention` names, or None.

    Each argument must name a percept; where one of the skill's elements
    has the parameter as its ``^id``, that percept must be of the element's
    type. The message suggests an entity of the type the skill wants.
    """
    known = {p.ident: p for p in percepts.items}
    for param, name in zip(skill.params, intention.args, strict=True):
        element = next((e for e in skill.rule.elements if e.ident.var == param), None)
        fitting = sorted(
            p.ident for p in percepts.items if element is None or p.kind == element.kind
        )
        hint = suggest_all(name, fitting, ENTITY_CUTOFF) or _one_of(fitting)
        percept = known.get(name)
        if percept is None:
            wanted = "an entity of the scenario's percepts"
            if element is not None:
                wanted = f"{_a(element.kind)} of the scenario's percepts"
            return (
                f"unknown entity {name} in {intention.text()}: expected {wanted}{hint}"
            )
        if element is not None and element.kind != percept.kind:
            return (
                f"{name} in {intention.text()} is {_a(percept.kind)}, but skill "
                f"{skill.name} matches ?{param} with {pattern_text(element)}: "
                f"expected {_a(element.kind)}{hint}"
            )
    return None


ENTITY_CUTOFF = 0.5
"""Entity names are short (``O9`` and ``O1`` are half alike): a lower cutoff."""


def _a(kind: str) -> str:
    """``a robot``, ``an object``."""
    return f"{'an' if kind[:1] in 'aeiou' else 'a'} {kind}"


def _one_of(names: list[str]) -> str:
    if not names:
        return ""
    shown = ", ".join(names[:5]) + (", ..." if len(names) > 5 else "")
    return f" (one of {shown})"


def why_not(skill: Skill, intention: Intention, state: State, threshold: float) -> str:
    """Why `intention` does not apply in `state` (`first_failure`), or `APPLIES`."""
    scene = Scene(state.percepts, state.beliefs, threshold)
    env = bind_skill(skill, intention.args)
    return first_failure(skill.rule, scene, env, tests=tests_text(skill))


def tests_text(skill: Skill) -> tuple[str, ...]:
    """The skill's ``:tests`` as written in its file."""
    return tuple(span_text(test.span) for test in skill.form.tests)


def first_failure(
    rule: Rule,
    scene: Scene,
    env: Mapping[str, Value],
    beliefs: bool = True,
    tests: Sequence[str] = (),
) -> str:
    """The first of `rule`'s patterns that fails in `scene` from `env`, or `APPLIES`.

    The patterns are matched in order; the first that no way of matching
    the ones before it lets match is named; if all match, the first of the
    ``:tests`` that fails with those before it (its text from `tests`, the
    tests as written), or the rule applies. Without `beliefs`, conditions
    on beliefs are left out (as retrieval leaves them out: they become
    subgoals).
    """
    conditions = tuple(
        c for c in rule.conditions if beliefs or not isinstance(c, BeliefPattern)
    )
    rule = replace(rule, conditions=conditions)
    patterns: tuple[Condition, ...] = (*rule.elements, *conditions)
    for count in range(1, len(patterns) + 1):
        prefix = replace(
            rule,
            elements=rule.elements[:count],
            conditions=conditions[: max(0, count - len(rule.elements))],
            binds=(),
            tests=(),
        )
        if next(match_rule(prefix, scene, env), None) is None:
            field = ":elements" if count <= len(rule.elements) else ":conditions"
            return f"its {field} pattern {pattern_text(patterns[count - 1])} fails"
    for count in range(1, len(rule.tests) + 1):
        prefix = replace(rule, tests=rule.tests[:count])
        if next(match_rule(prefix, scene, env), None) is None:
            shown = f" {tests[count - 1]}" if count <= len(tests) else ""
            return f"its :tests test{shown} fails"
    return APPLIES


APPLIES = "it applies"
"""What `why_not` says of an intention that applies."""


def why_still(
    kb: KnowledgeBase, intentions: Sequence[Intention], state: State, threshold: float
) -> str:
    """Why a simulation ended with no change: the first intention that fails.

    ``(deposit R1 S1 O1) does not apply: its :conditions pattern
    (robot-grasping ^id (?r ?s)) fails``; if every intention applies, that
    their controls change nothing.
    """
    for intention in intentions:
        skill = kb.skill(intention.skill)
        if skill is None:
            continue
        reason = why_not(skill, intention, state, threshold)
        if reason != APPLIES:
            return f"{intention.text()} does not apply: {reason}"
    names = " ".join(i.text() for i in intentions)
    verb = "applies" if len(intentions) == 1 else "apply"
    return f"{names} {verb}, but no control changes anything"


def pattern_text(pattern: Condition) -> str:
    """A pattern as written in its file (its text, or its span's)."""
    if isinstance(pattern, BeliefPattern) and pattern.text:
        return pattern.text
    return span_text(pattern.span)


def span_text(span: Span) -> str:
    """The text a span covers, its lines joined by single spaces."""
    lines = [span.source.line(n) for n in range(span.line, span.end_line + 1)]
    if len(lines) == 1:
        return lines[0][span.col - 1 : span.end_col - 1]
    lines[0] = lines[0][span.col - 1 :]
    lines[-1] = lines[-1][: span.end_col - 1]
    return " ".join(line.strip() for line in lines)
