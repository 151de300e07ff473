"""The fast tier's mental simulation: cycles run by the generated loop, one door.

`Runner.of` prepares the knowledge base's simulation loop
(`pugu.fast.loop`) for one set of intentions: each skill's generated rule
bound to its intention's entities. `Runner.run` yields ``(step, next
state)`` for every cycle from a state, as `pugu.cycle.reference_cycle`
would, value for value. Either declines (`pugu.fast.decline.Decline`)
where the reference must decide: knowledge or a skill without generated
code (or too large for the compiler), an intention whose arguments do not
fit its skill, and anything the loop declines or a fault in a rule. The
loop changes nothing it is given until it yields a cycle, so the door
(`pugu.cycle.cycles`) can run that cycle by the reference and start the
loop again after it.
"""

from __future__ import annotations

import contextvars
from collections.abc import Iterator, Sequence, Set

from pugu.fast.compiled import Compiled, compiled
from pugu.fast.decline import Decline, as_decline
from pugu.fast.kinds import Infer, Lookups, LoopArgs, SimulationLoop, SkillRule
from pugu.kb.load import Problem
from pugu.kb.model import BeliefPattern, Skill
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import Percepts, State
from pugu.mind.steps import Caps, Step
from pugu.records import record


@record
class Runner:
    """The generated simulation loop, ready for one set of intentions."""

    problem: Problem
    loop: SimulationLoop
    skills: tuple[tuple[Intention, SkillRule], ...]  # bound to their args
    caps: Caps
    infer: Infer
    code: Compiled
    lookups: dict[str, frozenset[tuple[str, ...]] | None]

    @staticmethod
    def of(
        problem: Problem,
        skills: Sequence[tuple[Intention, Skill]],
        caps: Caps,
        infer: Infer,
    ) -> Runner:
        """The loop with each intention's skill bound to its arguments.

        `infer` gives the next state's beliefs where the loop does not infer
        them inline (knowledge that is not all simple): the door of the
        belief closure (`pugu.inference.infer`), as the reference cycle uses.

        Raises:
            Decline: where the knowledge or a skill has no generated code (a
                shape left out, or too large for the compiler), or an
                intention's arguments do not fit its skill's parameters.
        """
        code = compiled(problem.kb)
        loop = code.loop()
        if loop is None:
            raise Decline("the knowledge has no simulation loop")
        bound: list[tuple[Intention, SkillRule]] = []
        for intention, skill in skills:
            binder = code.skill(skill)
            if binder is None or len(intention.args) != len(skill.params):
                raise Decline(f"no generated code for {intention.text()}")
            bound.append((intention, binder(*intention.args)))
        lookups = skill_lookups(skills)
        return Runner(problem, loop, tuple(bound), caps, infer, code, lookups)

    def run(
        self,
        state: State,
        index: int,
        target: Target,
        goals: Set[BeliefKey],
        done: set[BeliefKey],
        record: bool,
    ) -> Iterator[tuple[Step, State | None]]:
        """The loop's cycles from `state`; `done` changes as each is yielded.

        Raises:
            Decline: where the reference must run a cycle (none yielded then).
        """
        settings = self.problem.settings
        loop, columns = self._loop(state, record)
        args = LoopArgs(
            state=state,
            index=index,
            limit=settings.step_limit,
            target=target.key,
            negated=target.negated,
            goals=goals,
            done=done,
            record=record,
            skills=self.skills,
            caps=self.caps,
            threshold=settings.satisfaction_threshold,
            inference_threshold=settings.inference_threshold,
            max_beliefs=settings.max_beliefs,
            infer=self.infer,
            lookups=self._lookups(target),
        )
        try:
            if columns:  # numpy's error settings stay inside the loop
                yield from _in_context(loop(args))
            else:
                yield from loop(args)
        except Decline:
            raise
        except Exception as error:
            raise as_decline(error) from error

    def _lookups(self, target: Target) -> Lookups:
        """What the skills and `target` may look up (`skill_lookups`)."""
        found = dict(self.lookups)
        predicate, ids = target.key
        if predicate in found and found[predicate] is not None:
            found[predicate] = found[predicate] | {ids}  # type: ignore[operator]
        elif predicate not in found:
            found[predicate] = frozenset({ids})
        return found

    def _loop(self, state: State, record: bool) -> tuple[SimulationLoop, bool]:
        """The loop over the wide types of `state` if it has any and can, else the loop.

        The flag tells the loop over columns. A run that records its steps'
        controls and changes stays on the scalar loop (it writes them per
        entity), and so do types with controls.
        """
        if record:
            return self.loop, False
        capped = {kind for kind, _ in self.caps}
        wide = frozenset(wide_kinds(state.percepts) - capped)
        found = None
        if wide:
            from pugu.fast.columnstate import columnable  # numpy: wide scenes only

            wide = frozenset(k for k in wide if columnable(state.percepts, k))
            found = self.code.loop(wide) if wide else None
        return (self.loop, False) if found is None else (found, True)


def wide_kinds(percepts: Percepts) -> set[str]:
    """The types with `WIDE` entities or more (those already columns included)."""
    if percepts.columns:
        return set(percepts.columns)
    return {kind for kind, rows in percepts.rows.items() if len(rows) >= WIDE}


WIDE = 64
"""Entities of one type from which a run takes the type's rules as columns."""


def skill_lookups(
    skills: Sequence[tuple[Intention, Skill]],
) -> dict[str, frozenset[tuple[str, ...]] | None]:
    """The beliefs the intentions' skills may look up, by predicate.

    A belief pattern whose ids are all the skill's parameters or constants
    looks up one key; one with any other variable may read any belief of
    its predicate (None).
    """
    found: dict[str, set[tuple[str, ...]] | None] = {}
    for intention, skill in skills:
        env = dict(zip(skill.params, intention.args, strict=False))
        patterns = [*skill.rule.elements, *skill.rule.conditions, skill.target]
        for pattern in patterns:
            if not isinstance(pattern, BeliefPattern):
                continue
            ids = _ids(pattern, env)
            keys = found.setdefault(pattern.predicate, set())
            if ids is None or keys is None:
                found[pattern.predicate] = None
            else:
                keys.add(ids)
    return {k: None if v is None else frozenset(v) for k, v in found.items()}


def _ids(pattern: BeliefPattern, env: dict[str, str]) -> tuple[str, ...] | None:
    """The ids a pattern looks up with its skill bound, or None if it scans."""
    ids: list[str] = []
    for slot in pattern.ids:
        if slot.var is None:
            if not isinstance(slot.const, str):
                return None
            ids.append(slot.const)
        elif slot.var in env:
            ids.append(env[slot.var])
        else:
            return None
    return tuple(ids)


def _in_context(
    cycles: Iterator[tuple[Step, State | None]],
) -> Iterator[tuple[Step, State | None]]:
    """`cycles`, each computed in one context of its own (`contextvars`)."""
    context = contextvars.copy_context()
    while True:
        try:
            found = context.run(next, cycles)
        except StopIteration:
            return
        yield found
