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

from collections.abc import Iterator, Sequence, Set

from pugu.fast.compiled import compiled
from pugu.fast.decline import Decline, as_decline
from pugu.fast.kinds import Infer, LoopArgs, SimulationLoop, SkillRule
from pugu.kb.load import Problem
from pugu.kb.model import Skill
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import State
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
        return Runner(problem, loop, tuple(bound), caps, infer)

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
        )
        try:
            yield from self.loop(args)
        except Decline:
            raise
        except Exception as error:
            raise as_decline(error) from error
