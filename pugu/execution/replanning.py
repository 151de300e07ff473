"""Replanning: a new problem and plan from the perceived state."""

from __future__ import annotations

from dataclasses import replace

from pugu.kb.load import Problem
from pugu.lang import syntax
from pugu.mind.state import Percepts
from pugu.plans import MotionPlan, PlanResult
from pugu.simulation import Step
from pugu.task import plan_task


def perceived_problem(problem: Problem, percepts: Percepts) -> Problem:
    """`problem` with its initial percepts replaced by the perceived ones."""
    span = problem.percepts[0].span if problem.percepts else None
    records = tuple(
        syntax.Percept(p.kind, p.ident, p.attrs, span)  # type: ignore[arg-type]
        for p in percepts.items
    )
    return replace(problem, percepts=records)


def plan_motions(
    problem: Problem,
) -> tuple[PlanResult, tuple[tuple[MotionPlan, tuple[Step, ...]], ...]]:
    """The best plan's motion plans in order, each with its predicted steps."""
    result = plan_task(problem)
    if not result.plans:
        return result, ()
    motions = result.plans[0].motion_plans
    return result, tuple((m, tuple(m.trajectory(problem))) for m in motions)
