"""Why planning fell short: the lines ``pugu plan`` adds to a status.

A search that ends with no plan says why in a line or two, looked for again
from the start state, without a trace: the first goal no skill can be
retrieved for (no skill's ``:target`` names its concept, or the skills that
do have ``:elements`` or ``:tests`` that match nothing), else the first
intention retrieved for the first unmet goal and what stops it (conditions
that do not hold, a motion plan that does not reach its target, the
motion-plan limit). A partial plan names the goals its best plan misses; a
limit names the setting that raises it. The last line points at the trace
and ``pugu explain``, which say more.

Entry point: `shortfall`.
"""

from __future__ import annotations

from pugu.applies import first_failure, tests_text
from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.match import Scene
from pugu.mind.intentions import Target
from pugu.mind.state import State
from pugu.motion import Simulations
from pugu.plans import PlanResult, PlanStatus
from pugu.processing import initial_percepts
from pugu.retrieval import retrieve, unify
from pugu.search import Search
from pugu.simulation import problem_goals
from pugu.trace.tracer import NullTracer

MORE = "for more, plan with --trace run.jsonl, then run pugu explain run.jsonl"
"""The line that points at the trace and its explanation."""


def shortfall(problem: Problem, result: PlanResult) -> list[str]:
    """Why `result` is not solved, in a line or two, then `MORE`; none if solved."""
    if result.status is PlanStatus.SOLVED:
        return []
    if result.status is PlanStatus.PARTIAL:
        unmet = result.plans[0].unmet if result.plans else ()
        missed = ", ".join(g.text() for g in unmet) or "a goal"
        return [f"partial: the best plan misses {missed}", MORE]
    if result.status is PlanStatus.LIMIT_REACHED:
        limit = result.limit or "limit"
        return [
            f"limit: the search stopped at setting {limit} "
            f"{getattr(problem.settings, limit.replace('-', '_'), '')} "
            f"(raise it with --set {limit}=VALUE)",
            MORE,
        ]
    return [f"no plan: {_no_plan(problem)}", MORE]


def _no_plan(problem: Problem) -> str:
    """The first reason found, from the start state, why no plan exists."""
    search = Search(problem, Simulations(problem, NullTracer()), NullTracer())
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    unmet = [g for g in problem_goals(problem) if not search.satisfied(state, g)]
    for goal in unmet:
        if not any(retrieve(problem, state, goal, search.applicable)):
            return f"no skill can be retrieved for goal {goal.text()}: " + (
                _unretrievable(problem, state, goal)
            )
    for goal in unmet:
        for intention, conditions in retrieve(problem, state, goal, search.applicable):
            held = [c for c in conditions if search.satisfied(state, c)]
            if len(held) < len(conditions):
                missing = next(c for c in conditions if c not in held)
                needs = (
                    f"{intention.text()}, retrieved for goal {goal.text()}, needs "
                    f"{missing.text()} first"
                )
                if not any(retrieve(problem, state, missing, search.applicable)):
                    return f"{needs}, and no skill can be retrieved for it"
                return (
                    f"{needs}, and no plan achieved it within setting "
                    f"max-motion-plans {problem.settings.max_motion_plans}"
                )
            if problem.settings.max_motion_plans < 1:
                return "the setting max-motion-plans allows no motion plan"
            if search.motion(state, intention, frozenset()) is None:
                return (
                    f"the motion plan of {intention.text()}, retrieved for goal "
                    f"{goal.text()}, does not reach its target (setting step-limit "
                    f"{problem.settings.step_limit})"
                )
    return (
        "every intention retrieved for the goals failed later in the search "
        f"(setting max-motion-plans {problem.settings.max_motion_plans})"
    )


def _unretrievable(problem: Problem, state: State, goal: Target) -> str:
    """Why no skill is retrieved for `goal`: no target, or what fails."""
    predicate = goal.key[0]
    skills = [
        s for s in problem.kb.skills_for(predicate) if s.target.negated == goal.negated
    ]
    if not skills:
        shown = f"(not ({predicate} ...))" if goal.negated else f"({predicate} ...)"
        return f"no skill has a :target {shown}"
    scene = Scene(
        state.percepts, state.beliefs, problem.settings.satisfaction_threshold
    )
    reasons = []
    for skill in skills:
        env = unify(skill.target, goal.key[1])
        if env is None:
            reasons.append(f"skill {skill.name}'s :target does not fit its ids")
            continue
        failure = first_failure(
            skill.rule, scene, env, beliefs=False, tests=tests_text(skill)
        )
        reasons.append(f"skill {skill.name}: {failure}")
    return "; ".join(reasons)
