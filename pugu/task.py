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

Skill retrieval is `pugu.retrieval`, ranking `pugu.ranking`. Entry point:
`plan_task`.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import dataclass, field, replace

from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.kb.model import Rule
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.semantics import satisfied
from pugu.mind.state import State
from pugu.motion import Simulations, plan_motion
from pugu.plans import (
    PlanNode,
    PlanResult,
    PlanStatus,
    Role,
    SearchStats,
)
from pugu.processing import initial_percepts
from pugu.ranking import rank
from pugu.records import record
from pugu.retrieval import retrieve
from pugu.simulation import problem_goals
from pugu.trace.events import TaskNode
from pugu.trace.tracer import NullTracer, Tracer


class _LimitReached(Exception):
    """Unwinds the search when a node or CPU-time limit is hit."""

    def __init__(self, limit: str) -> None:
        super().__init__(limit)
        self.limit = limit


@record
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


@record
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
        return frozenset(
            b.key for b in state.beliefs if satisfied(b.veracity, threshold)
        )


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
    chosen = complete or partial
    plans = rank(problem, tracer, [(s.node, s.complete) for s in chosen])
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
        found_here = retrieve(search.problem, focus.state, goal, search.applicable)
        for intention, conditions in found_here:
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
