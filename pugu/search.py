"""The task planner's bookkeeping (paper 4.1): problems in focus, solutions, limits.

A `Focus` is a (sub)problem the search works on; a `Solution` a solved one,
with its plan node and what it leaves achieved; `Found` the distinct
solutions so far and the rule that stops the search. `Search` holds what one
planning call shares: the simulations, the tracer, the node count and the
node and CPU-time limits (`LimitReached` unwinds the search when one is
hit), whether a branch was cut by the motion-plan budget (iterative
deepening goes on only then) and the motion plans made so far. Used by the
means-ends search (`pugu.task`) and its forward-chaining fallback
(`pugu.forward`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

from pugu.kb.load import Problem
from pugu.kb.model import Rule
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.semantics import satisfied
from pugu.mind.state import Percepts, State
from pugu.motion import Simulations, plan_motion
from pugu.plans import MotionPlan, PlanNode, Role
from pugu.records import record
from pugu.trace.events import TaskNode
from pugu.trace.tracer import Tracer


class LimitReached(Exception):
    """Unwinds the search when a node or CPU-time limit is hit."""

    def __init__(self, limit: str) -> None:
        super().__init__(limit)
        self.limit = limit


@record
class Focus:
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
    bridged: int = 0  # forward steps in a row that led here (`pugu.task` bridges)


@record
class Solution:
    """A solved (sub)problem: its plan node and what it leaves behind."""

    node: PlanNode
    achieved: frozenset[BeliefKey]
    motion_plans: int
    complete: bool

    def utility(self) -> float:
        """The utility of every motion plan in it."""
        return sum(m.utility for m in self.node.motion_plans())

    def signature(self) -> tuple[tuple[Intention, ...], ...]:
        """What tells distinct plans apart: their motion plans' intentions."""
        return tuple(m.intentions for m in self.node.motion_plans())


Reach = tuple[frozenset[Target], frozenset[BeliefKey], frozenset[BeliefKey], bool]
"""What makes two right subproblems alike: goals, satisfied beliefs, achieved."""


@dataclass
class Search:
    """The mutable bookkeeping of one planning call."""

    problem: Problem
    sims: Simulations
    tracer: Tracer
    started: float = field(default_factory=time.process_time)
    nodes: int = 0
    applicable: dict[str, Rule] = field(default_factory=dict)
    cuts: int = 0  # branches cut by the motion-plan budget so far
    deeper: bool = False  # a later pass will search with a larger budget
    motions: dict[
        tuple[Percepts, Intention, frozenset[BeliefKey]], MotionPlan | None
    ] = field(default_factory=dict)
    reached: dict[Reach, int] = field(default_factory=dict)  # right subproblems

    def skipped(self, focus: Focus) -> str | None:
        """Why `focus` is not searched, if it is not.

        A *state loop* (the same goals and satisfied beliefs as an
        ancestor); for a down subproblem, a *goal loop* (the same goals as
        an ancestor); in utility-guided search, a right subproblem reached
        before (`reached_before`).
        """
        goals = frozenset(focus.goals)
        satisfied = self.satisfied_keys(focus.state)
        for ancestor_goals, ancestor_satisfied in focus.ancestors:
            if ancestor_goals == goals and ancestor_satisfied == satisfied:
                return "state loop: same goals and satisfied beliefs as an ancestor"
            if focus.role is Role.DOWN and ancestor_goals == goals:
                return "goal loop: same goals as an ancestor"
        guided = self.problem.settings.utility_guided
        if focus.role is Role.RIGHT and guided and self.reached_before(focus):
            return "reached before: the same beliefs and goals, by another order"
        return None

    def reached_before(self, focus: Focus) -> bool:
        """Whether a right subproblem like `focus` was searched with as large a budget.

        Like: the same goals, satisfied beliefs, achieved goals and partial-plan
        rule, in this pass (`new_pass` forgets them). Otherwise `focus` is
        remembered. Like the state loops (and forward chaining's states), this
        knows a state by its satisfied beliefs, not its attribute values: the
        order searched first is kept, not the better of two.
        """
        key = (
            frozenset(focus.goals),
            self.satisfied_keys(focus.state),
            focus.achieved,
            focus.partial_ok,
        )
        if self.reached.get(key, -1) >= focus.budget:
            return True
        self.reached[key] = focus.budget
        return False

    def motion(
        self, state: State, intention: Intention, achieved: frozenset[BeliefKey]
    ) -> MotionPlan | None:
        """The motion plan for `intention` from `state`, planned once a pass."""
        key = (state.percepts, intention, achieved)
        if key not in self.motions:
            result = plan_motion(self.problem, state, intention, achieved, self.sims)
            self.motions[key] = result.plan
        return self.motions[key]

    def new_pass(self, deeper: bool) -> None:
        """Start a pass of iterative deepening (`deeper`: not the last one).

        A traced search plans its motion plans again in each pass (their
        simulations stay memoised), so that each pass reports the motion
        plans it uses.
        """
        self.deeper = deeper
        self.reached.clear()
        if self.tracer.active:
            self.motions.clear()

    def new_node(self) -> int:
        """A fresh node number, or `LimitReached` past a limit."""
        settings = self.problem.settings
        if self.nodes >= settings.node_limit:
            raise LimitReached("node-limit")
        if time.process_time() - self.started > settings.cpu_limit:
            raise LimitReached("cpu-limit")
        self.nodes += 1
        return self.nodes

    def report(
        self,
        focus: Focus,
        status: str,
        intention: Intention | None = None,
        reason: str | None = None,
        conditions: tuple[Target, ...] = (),
        role: Role | str | None = None,
    ) -> None:
        """A `TaskNode` event about `focus` (with `role` instead of its own)."""
        if self.tracer.active:
            skill = self.problem.kb.skill(intention.skill) if intention else None
            named = focus.role if role is None else role
            self.tracer.emit(
                TaskNode(
                    node=focus.node,
                    parent=focus.parent,
                    role=str(named),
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
        """The texts of the goals that do not hold in `state`."""
        return tuple(g.text() for g in goals if not self.satisfied(state, g))

    def satisfied(self, state: State, goal: Target) -> bool:
        """Whether `goal` holds in `state`."""
        threshold = self.problem.settings.satisfaction_threshold
        return state.satisfied(goal.key, threshold, goal.negated)

    def satisfied_keys(self, state: State) -> frozenset[BeliefKey]:
        """The keys of the beliefs that hold in `state`."""
        threshold = self.problem.settings.satisfaction_threshold
        return frozenset(
            b.key for b in state.beliefs if satisfied(b.veracity, threshold)
        )

    def remaining(self, state: State, goals: tuple[Target, ...]) -> int:
        """How many of `goals` do not hold in `state`."""
        return sum(1 for g in goals if not self.satisfied(state, g))


class Found:
    """The distinct solutions found so far, and the stopping rule.

    Solutions with the same motion plans count once. The search stops after
    ``max-solutions`` complete ones, counting (with ``positive-solutions``,
    as the paper says) only those whose utility is positive.
    """

    def __init__(self, problem: Problem) -> None:
        self.settings = problem.settings
        self.seen: set[tuple[tuple[Intention, ...], ...]] = set()
        self.complete: list[Solution] = []
        self.partial: list[Solution] = []
        self.counted = 0

    def enough(self, solution: Solution) -> bool:
        """Keep `solution` unless seen; whether the search may stop now."""
        signature = solution.signature()
        if signature in self.seen:
            return False
        self.seen.add(signature)
        if not solution.complete:
            self.partial.append(solution)
            return False
        self.complete.append(solution)
        if not self.settings.positive_solutions or solution.utility() > 0:
            self.counted += 1
        return self.counted >= self.settings.max_solutions
