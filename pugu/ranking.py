"""Ranking task plans (paper 4.1): by average utility over their motion plans.

A plan's average utility is its utility over the sum of its motion plans'
steps. The ranking is also reported to the tracer, with what each motion
plan achieved and the sources of its negative utility.

Entry point: `rank`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Protocol

from pugu.errors import PugEvaluationError
from pugu.kb.load import Problem
from pugu.lang.syntax import MotiveKind
from pugu.mind.beliefs import key_text
from pugu.mind.intentions import Intention
from pugu.plans import MotionPlan, PlanNode, TaskPlan
from pugu.simulation import problem_goals
from pugu.trace.events import PlansRanked, source_summary
from pugu.trace.tracer import Tracer


def rank(
    problem: Problem, tracer: Tracer, solutions: Sequence[tuple[PlanNode, bool]]
) -> tuple[TaskPlan, ...]:
    """Distinct plans, best first, with a `PlansRanked` event.

    Each solution is a plan tree and whether it is complete; no two have
    the same motion plans (`pugu.task` keeps one of each). A plan whose end
    holds more of the top-level goals ranks first (every complete plan holds
    them all, so this orders partial plans only), then the best average
    utility; ties go to fewer steps, then to the skills' order in the
    knowledge file.
    """
    plans = [
        _plan(problem, node, node.motion_plans(), complete)
        for node, complete in solutions
    ]
    plans.sort(
        key=lambda p: (
            -len(p.held),  # all the same for complete plans
            -p.score,  # the average utility unless sampled
            p.steps,
            [_intention_order(problem, m.primary) for m in p.motion_plans],
        )
    )
    if tracer.active:
        tracer.emit(
            PlansRanked(
                plans=tuple(
                    {
                        "rank": rank,
                        "complete": p.complete,
                        "average_utility": p.average_utility,
                        "utility": p.utility,
                        "steps": p.steps,
                        "motion_plans": [
                            [i.text() for i in m.intentions] for m in p.motion_plans
                        ],
                        "motion_details": [
                            _motion_json(problem, m) for m in p.motion_plans
                        ],
                        "goals_held": [g.text() for g in p.held],
                        "goals_unmet": [g.text() for g in p.unmet],
                        "goals_undone": [key_text(k) for k in p.undone],
                        "negative_states": p.negative_states,
                        **sampled_json(p),
                    }
                    for rank, p in enumerate(plans, 1)
                )
            )
        )
    return tuple(plans)


def _plan(
    problem: Problem,
    node: PlanNode,
    motions: tuple[MotionPlan, ...],
    complete: bool,
) -> TaskPlan:
    """The task plan of a solution, with what holds at its end."""
    threshold = problem.settings.satisfaction_threshold
    goals = problem_goals(problem)
    final = node.final
    held = tuple(g for g in goals if final.satisfied(g.key, threshold, g.negated))
    achieved = {k for m in motions for k in m.achieved_after - m.achieved_before}
    undone = tuple(
        g.key for g in goals if not g.negated and g.key in achieved and g not in held
    )
    return TaskPlan(
        root=node,
        utility=plan_utility(motions),
        steps=sum(m.steps for m in motions),
        complete=complete,
        held=held,
        unmet=tuple(g for g in goals if g not in held),
        undone=undone,
        negative_states=sum(len({e.step for e in m.negative}) for m in motions),
    )


class Scored(Protocol):
    """A motion plan or a simulation: its intentions and its utility."""

    @property
    def intentions(self) -> tuple[Intention, ...]:
        """The primary intention first."""

    @property
    def utility(self) -> float:
        """The utility summed over its trajectory."""


def plan_utility(motions: Sequence[Scored]) -> float:
    """The utility of a task plan: its motion plans' utilities, summed.

    Each motion plan's utility is finite (`pugu.faults.check_utility`), but
    their sum can still overflow; that is refused like every other sum
    that overflows, naming each motion plan and its utility.
    """
    total = sum(m.utility for m in motions)
    if not math.isfinite(total):
        parts = ", ".join(
            f"{' '.join(i.text() for i in m.intentions)} {m.utility!r}" for m in motions
        )
        raise PugEvaluationError(
            f"the utility of a task plan summed to {total} over its motion "
            f"plans ({parts}): expected a finite total"
        )
    return total


def _motion_json(problem: Problem, motion: MotionPlan) -> dict[str, Any]:
    """A ranked motion plan's outcome: what it achieved and what it cost."""
    achieved = sorted(motion.achieved_after - motion.achieved_before)
    motives = [m for m in problem.kb.motives if m.kind is MotiveKind.ACHIEVEMENT]
    return {
        "target": motion.target.text(),
        "steps": motion.steps,
        "utility": motion.utility,
        "achieved": [
            {
                "goal": key_text(key),
                "motives": [m.name for m in motives if m.head.predicate == key[0]],
            }
            for key in achieved
        ],
        "negative_sources": source_summary(e.to_json() for e in motion.negative),
        **sampled_json(motion),
    }


def sampled_json(plan: MotionPlan | TaskPlan) -> dict[str, Any]:
    """``{"samples": ...}`` for a sampled plan or motion plan, else nothing.

    Unsampled output is unchanged: the field is left out.
    """
    samples = plan.samples
    return {} if samples is None else {"samples": samples.to_json()}


def _intention_order(
    problem: Problem, intention: Intention
) -> tuple[int, tuple[str, ...]]:
    skill = problem.kb.skill(intention.skill)
    return (skill.rule.order if skill else -1, intention.args)
