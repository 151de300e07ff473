"""Task planning (paper 4.1): means-ends search over problem decompositions.

The search walks an OR tree of partial plans depth first. The focus problem
(a state and goals) is solved by retrieving skills whose target unifies with
one of its unsatisfied goals (in goal order; the skill's ``:elements`` and
``:tests`` must match the state); when the intention's conditions do not
hold, a down subproblem whose goals are all of those conditions is solved
first; then the motion planner builds a motion plan; if goals remain, a
right subproblem starts from the motion plan's final state. Goal loops are
checked on down subproblems only; any subproblem is rejected on a state loop
(the same goals and set of satisfied beliefs as an ancestor). Candidates
with more motion plans than the limit are dropped; the search stops after
enough solutions, or at the node or CPU-time limit. Plans are ranked by
average utility (utility over the sum of motion-plan steps).

Entry point: `plan_task`.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from pugu.infer import infer
from pugu.kb.load import Problem
from pugu.kb.model import BeliefPattern, Rule, Skill
from pugu.lang.syntax import MotiveKind, Value
from pugu.match import Scene, ground_ids, match_rule
from pugu.mind.beliefs import BeliefKey, key_text
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.state import State
from pugu.motion import Simulations, plan_motion
from pugu.plans import (
    MotionPlan,
    PlanNode,
    PlanResult,
    PlanStatus,
    Role,
    SearchStats,
    TaskPlan,
)
from pugu.processing import initial_percepts
from pugu.simulate import problem_goals
from pugu.trace.events import PlansRanked, TaskNode, source_summary
from pugu.trace.tracer import NullTracer, Tracer


class _LimitReached(Exception):
    """Unwinds the search when a node or CPU-time limit is hit."""

    def __init__(self, limit: str) -> None:
        super().__init__(limit)
        self.limit = limit


@dataclass(frozen=True, slots=True)
class _Focus:
    """A (sub)problem to solve, with what loop checks and budgets need."""

    state: State
    goals: tuple[Target, ...]
    role: Role
    achieved: frozenset[BeliefKey]
    budget: int  # motion plans this subproblem may still use
    partial_ok: bool  # on the top problem's right chain
    ancestors: tuple[tuple[frozenset[Target], frozenset[BeliefKey]], ...]
    node: int
    parent: int | None


@dataclass(frozen=True, slots=True)
class _Solution:
    """A solved (sub)problem: its plan node and what it leaves behind."""

    node: PlanNode
    achieved: frozenset[BeliefKey]
    motion_plans: int
    complete: bool


@dataclass
class _Search:
    """The mutable bookkeeping of one planning call."""

    problem: Problem
    sims: Simulations
    tracer: Tracer
    started: float = field(default_factory=time.process_time)
    nodes: int = 0
    applicable: dict[str, Rule] = field(default_factory=dict)

    def new_node(self) -> int:
        settings = self.problem.settings
        if self.nodes >= settings.node_limit:
            raise _LimitReached("node-limit")
        if time.process_time() - self.started > settings.cpu_limit:
            raise _LimitReached("cpu-limit")
        self.nodes += 1
        return self.nodes

    def report(
        self,
        focus: _Focus,
        status: str,
        intention: Intention | None = None,
        reason: str | None = None,
        conditions: tuple[Target, ...] = (),
    ) -> None:
        if self.tracer.active:
            skill = self.problem.kb.skill(intention.skill) if intention else None
            self.tracer.emit(
                TaskNode(
                    node=focus.node,
                    parent=focus.parent,
                    role=focus.role.value,
                    status=status,
                    goals=tuple(g.text() for g in focus.goals),
                    unsatisfied=self.unmet(focus.state, focus.goals),
                    intention=intention.text() if intention else None,
                    goal=target_of(skill, intention.args).text()
                    if skill and intention and status == "candidate"
                    else None,
                    conditions=tuple(c.text() for c in conditions),
                    unmet=self.unmet(focus.state, conditions),
                    reason=reason,
                )
            )

    def unmet(self, state: State, goals: tuple[Target, ...]) -> tuple[str, ...]:
        return tuple(g.text() for g in goals if not self.satisfied(state, g))

    def satisfied(self, state: State, goal: Target) -> bool:
        threshold = self.problem.settings.satisfaction_threshold
        return state.satisfied(goal.key, threshold, goal.negated)

    def satisfied_keys(self, state: State) -> frozenset[BeliefKey]:
        threshold = self.problem.settings.satisfaction_threshold
        return frozenset(b.key for b in state.beliefs if b.veracity >= threshold)


def plan_task(problem: Problem, tracer: Tracer | None = None) -> PlanResult:
    """Search for task plans for the problem's goals from its initial state."""
    tracer = tracer or NullTracer()
    search = _Search(problem, Simulations(problem, tracer), tracer)
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    complete: list[_Solution] = []
    partial: list[_Solution] = []
    limit: str | None = None
    try:
        root = _Focus(
            state,
            problem_goals(problem),
            Role.TOP,
            frozenset(),
            problem.settings.max_motion_plans,
            True,
            (),
            search.new_node(),
            None,
        )
        for solution in _solve(search, root):
            (complete if solution.complete else partial).append(solution)
            if len(complete) >= problem.settings.max_solutions:
                break
    except _LimitReached as reached:
        limit = reached.limit
    plans = _rank(search, complete or partial)
    status = _status(limit, complete, partial)
    stats = SearchStats(
        nodes=search.nodes,
        simulations=search.sims.runs,
        simulated_states=search.sims.states,
        motion_plans=sum(len(p.motion_plans) for p in plans),
        seconds=time.process_time() - search.started,
    )
    return PlanResult(status=status, plans=plans, stats=stats, limit=limit)


def _status(
    limit: str | None, complete: list[_Solution], partial: list[_Solution]
) -> PlanStatus:
    if limit is not None:
        return PlanStatus.LIMIT_REACHED
    if complete:
        return PlanStatus.SOLVED
    return PlanStatus.PARTIAL if partial else PlanStatus.NO_PLAN


def _rank(search: _Search, solutions: list[_Solution]) -> tuple[TaskPlan, ...]:
    seen: set[tuple[tuple[Intention, ...], ...]] = set()
    plans: list[TaskPlan] = []
    for solution in solutions:
        motions = solution.node.motion_plans()
        signature = tuple(m.intentions for m in motions)
        if signature in seen:
            continue
        seen.add(signature)
        plans.append(
            TaskPlan(
                root=solution.node,
                utility=sum(m.utility for m in motions),
                steps=sum(m.steps for m in motions),
                complete=solution.complete,
            )
        )
    plans.sort(
        key=lambda p: (
            -p.average_utility,
            p.steps,
            [_intention_order(search, m.primary) for m in p.motion_plans],
        )
    )
    if search.tracer.active:
        search.tracer.emit(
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
                            _motion_json(search, m) for m in p.motion_plans
                        ],
                    }
                    for rank, p in enumerate(plans, 1)
                )
            )
        )
    return tuple(plans)


def _motion_json(search: _Search, motion: MotionPlan) -> dict[str, Any]:
    """A ranked motion plan's outcome: what it achieved and what it cost."""
    achieved = sorted(motion.achieved_after - motion.achieved_before)
    motives = [m for m in search.problem.kb.motives if m.kind is MotiveKind.ACHIEVEMENT]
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
    }


def _intention_order(
    search: _Search, intention: Intention
) -> tuple[int, tuple[str, ...]]:
    skill = search.problem.kb.skill(intention.skill)
    return (skill.rule.order if skill else -1, intention.args)


def _solve(search: _Search, focus: _Focus) -> Iterator[_Solution]:
    """Every solution of `focus`, depth first, best-first within each choice."""
    search.report(focus, "expanded")
    if all(search.satisfied(focus.state, g) for g in focus.goals):
        search.report(focus, "solved")
        node = PlanNode(
            role=focus.role,
            initial=focus.state,
            goals=focus.goals,
            down=None,
            motion=None,
            right=None,
            final=focus.state,
        )
        yield _Solution(node, focus.achieved, 0, True)
        return
    reason = _loop(search, focus)
    if reason is not None:
        search.report(focus, "failed", reason=reason)
        return
    found = False
    for goal in focus.goals:
        if search.satisfied(focus.state, goal):
            continue
        for intention, conditions in _retrieve(search, focus.state, goal):
            for solution in _try(search, focus, intention, conditions):
                found = True
                yield solution
    if not found:
        search.report(focus, "failed", reason="no candidate intention succeeded")


def _loop(search: _Search, focus: _Focus) -> str | None:
    goals = frozenset(focus.goals)
    satisfied = search.satisfied_keys(focus.state)
    for ancestor_goals, ancestor_satisfied in focus.ancestors:
        if ancestor_goals == goals and ancestor_satisfied == satisfied:
            return "state loop: same goals and satisfied beliefs as an ancestor"
        if focus.role is Role.DOWN and ancestor_goals == goals:
            return "goal loop: same goals as an ancestor"
    return None


def _retrieve(
    search: _Search, state: State, goal: Target
) -> Iterator[tuple[Intention, tuple[Target, ...]]]:
    """Skills whose target unifies with `goal`, bound by matching the state."""
    problem = search.problem
    scene = Scene(
        state.percepts, state.beliefs, problem.settings.satisfaction_threshold
    )
    for skill in problem.kb.skills_for(goal.key[0]):
        if skill.target.negated != goal.negated:
            continue
        env = _unify(skill.target, goal.key[1])
        if env is None:
            continue
        seen: list[Intention] = []
        for match in match_rule(_applicability(search, skill), scene, env):
            args = tuple(str(match.get(p, "")) for p in skill.params)
            intention = Intention(skill.name, args)
            if "" in args or intention in seen:
                continue
            seen.append(intention)
            yield intention, _conditions(skill, match)


def _unify(pattern: BeliefPattern, ids: tuple[str, ...]) -> dict[str, Value] | None:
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


def _applicability(search: _Search, skill: Skill) -> Rule:
    """The skill's rule without its belief conditions: elements, tests, binds."""
    rule = search.applicable.get(skill.name)
    if rule is None:
        kept = tuple(
            c for c in skill.rule.conditions if not isinstance(c, BeliefPattern)
        )
        rule = replace(skill.rule, conditions=kept)
        search.applicable[skill.name] = rule
    return rule


def _conditions(skill: Skill, env: Mapping[str, Value]) -> tuple[Target, ...]:
    targets: list[Target] = []
    for condition in skill.rule.conditions:
        if isinstance(condition, BeliefPattern):
            ids = ground_ids(condition.ids, env)
            if ids is not None:
                targets.append(Target((condition.predicate, ids), condition.negated))
    return tuple(targets)


def _child(
    search: _Search,
    focus: _Focus,
    state: State,
    goals: tuple[Target, ...],
    role: Role,
    achieved: frozenset[BeliefKey],
    budget: int,
) -> _Focus:
    ancestry = (frozenset(focus.goals), search.satisfied_keys(focus.state))
    return _Focus(
        state,
        goals,
        role,
        achieved,
        budget,
        focus.partial_ok and role is Role.RIGHT,
        (*focus.ancestors, ancestry),
        search.new_node(),
        focus.node,
    )


def _try(
    search: _Search, focus: _Focus, intention: Intention, conditions: tuple[Target, ...]
) -> Iterator[_Solution]:
    """Solutions that use `intention` as the focus problem's motion plan."""
    search.report(focus, "candidate", intention, conditions=conditions)
    if all(search.satisfied(focus.state, c) for c in conditions):
        yield from _after_down(search, focus, intention, None)
        return
    down = _child(
        search,
        focus,
        focus.state,
        conditions,
        Role.DOWN,
        focus.achieved,
        focus.budget - 1,
    )
    for solution in _solve(search, down):
        if solution.complete:
            yield from _after_down(search, focus, intention, solution)


def _after_down(
    search: _Search, focus: _Focus, intention: Intention, down: _Solution | None
) -> Iterator[_Solution]:
    used = down.motion_plans if down else 0
    before = down.node.final if down else focus.state
    achieved = down.achieved if down else focus.achieved
    if used + 1 > focus.budget:
        search.report(focus, "failed", intention, "motion-plan limit")
        return
    result = plan_motion(search.problem, before, intention, achieved, search.sims)
    if result.plan is None:
        search.report(focus, "failed", intention, "motion plan did not reach target")
        return
    motion = result.plan
    node = PlanNode(
        role=focus.role,
        initial=focus.state,
        goals=focus.goals,
        down=down.node if down else None,
        motion=motion,
        right=None,
        final=motion.final,
    )
    if all(search.satisfied(motion.final, g) for g in focus.goals):
        search.report(focus, "solved", intention)
        yield _Solution(node, motion.achieved_after, used + 1, True)
        return
    right = _child(
        search,
        focus,
        motion.final,
        focus.goals,
        Role.RIGHT,
        motion.achieved_after,
        focus.budget - used - 1,
    )
    found = False
    for solution in _solve(search, right):
        found = True
        yield _Solution(
            replace(node, right=solution.node, final=solution.node.final),
            solution.achieved,
            used + 1 + solution.motion_plans,
            solution.complete,
        )
    if not found and focus.partial_ok:
        yield _Solution(node, motion.achieved_after, used + 1, False)
