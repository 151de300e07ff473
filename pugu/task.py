"""Task planning (paper 4.1): means-ends search over problem decompositions.

The search walks an OR tree of partial plans depth first. The focus problem
(a state and goals) is solved by retrieving skills whose target unifies with
one of its unsatisfied goals (the skill's ``:elements`` and ``:tests`` must
match the state), tried in goal order (the paper's, ``utility-guided`` 0) or,
by default, those whose conditions hold first, best motion plan first; when
the intention's conditions do not hold, a down subproblem whose goals are
all of those conditions is solved first; then the motion planner builds a
motion plan; if goals remain, a right subproblem starts from the motion
plan's final state. Goal loops are checked on down subproblems only; any
subproblem is rejected on a state loop (the same goals and set of satisfied
beliefs as an ancestor). Candidates with more motion plans than the limit
are dropped. ``utility-guided`` 2 runs the search in passes that deepen the
motion-plan budget one plan at a time. When means-ends analysis finds no
complete plan, or its first plan undoes a goal it achieved, forward
chaining (`pugu.forward`) searches too; a subproblem for which nothing is
retrieved takes one forward step (an intention that applies) and goes on by
means-ends analysis from where it leads (`_bridge`). The search
stops after enough distinct solutions with positive utility, or at the node
or CPU-time limit. Plans are ranked by goals held at their end, then
average utility (utility over the sum of motion-plan steps).

The bookkeeping is `pugu.search`, skill retrieval `pugu.retrieval`, ranking
`pugu.ranking`. Entry point: `plan_task`.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import replace

from pugu.forward import (
    FORWARD,
    NOTHING_RETRIEVED,
    UNDOES,
    Forward,
    applicable,
    forward,
)
from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import State
from pugu.motion import Simulations
from pugu.plans import (
    PlanNode,
    PlanResult,
    PlanStatus,
    Role,
    SearchStats,
)
from pugu.processing import initial_percepts
from pugu.ranking import rank
from pugu.retrieval import retrieve
from pugu.search import Focus, Found, LimitReached, Search, Solution
from pugu.simulation import problem_goals
from pugu.trace.tracer import NullTracer, Tracer


def plan_task(problem: Problem, tracer: Tracer | None = None) -> PlanResult:
    """Search for task plans for the problem's goals from its initial state."""
    tracer = tracer or NullTracer()
    search = Search(problem, Simulations(problem, tracer), tracer)
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    found = Found(problem)
    limit: str | None = None
    try:
        for solution in _solutions(search, state):
            if found.enough(solution):
                break
    except LimitReached as reached:
        limit = reached.limit
    chosen = found.complete or found.partial
    plans = rank(problem, tracer, [(s.node, s.complete) for s in chosen])
    status = _status(limit, found.complete, found.partial)
    stats = SearchStats(
        nodes=search.nodes,
        simulations=search.sims.runs,
        simulated_states=search.sims.states,
        sampled_states=search.sims.sampled,
        motion_plans=sum(len(p.motion_plans) for p in plans),
        seconds=time.process_time() - search.started,
    )
    return PlanResult(status=status, plans=plans, stats=stats, limit=limit)


DEEPENING = 2
"""The ``utility-guided`` value that deepens the budget pass by pass."""


def _solutions(search: Search, state: State) -> Iterator[Solution]:
    """Solutions of the top problem, in the order the search mode gives.

    Below `DEEPENING`: one depth-first search within the motion-plan
    budget, with forward chaining where `_top` says. At
    `DEEPENING`, the budget deepens one motion plan at a time (iterative
    deepening), and each pass yields the solutions with that many motion
    plans: means-ends analysis's, then forward chaining's one layer deeper
    (forward chaining runs in every pass unless the first pass found a
    complete plan). A pass before the last keeps no partial plan whose
    right subproblem was cut by the budget (a later pass goes on there);
    the last keeps every partial plan, as depth-first search would. A
    pass where no branch was cut leaves nothing to means-ends analysis in
    deeper passes; the search stops then once forward chaining is done, or
    at the budget.
    """
    problem = search.problem
    budget = problem.settings.max_motion_plans
    goals = problem_goals(problem)
    if problem.settings.utility_guided < DEEPENING:
        yield from _top(search, state, goals, budget)
        return
    chaining: Forward | None = None
    complete = exhausted = False
    for depth in range(1, budget + 1):
        search.new_pass(deeper=depth < budget)
        root = _root(search, state, goals, depth)
        search.report(root, "pass", reason=f"pass {depth}: {_plans(depth)}")
        cuts = search.cuts
        for solution in () if exhausted else _solve(search, root):
            last = not search.deeper and not solution.complete  # as depth first
            if solution.motion_plans == depth or depth == 1 or last:
                complete = complete or solution.complete
                yield solution
        exhausted = exhausted or search.cuts == cuts  # deeper passes find no more
        if not complete and chaining is None:
            chaining = Forward(search, replace(root, budget=budget))
        if chaining is not None and chaining.open:
            for solution in chaining.deeper(root):
                complete = True
                yield solution
        if exhausted and (chaining is None or not chaining.open):
            return


def _plans(count: int) -> str:
    """``at most N motion plans`` (one plan, several)."""
    return f"at most {count} motion plan{'' if count == 1 else 's'}"


def _top(
    search: Search, state: State, goals: tuple[Target, ...], budget: int
) -> Iterator[Solution]:
    """The top problem's solutions by means-ends, and by forward chaining.

    Forward chaining runs when means-ends analysis finds no complete plan,
    or, first, when the first complete plan it finds undoes a goal it had
    achieved (the goals interact): then for plans with fewer motion plans.
    """
    root = _root(search, state, goals, budget)
    complete = False
    for solution in _solve(search, root):
        if solution.complete and not complete and _undoes(search, solution, goals):
            shorter = replace(root, budget=solution.motion_plans - 1)
            yield from forward(search, shorter, UNDOES)
        complete = complete or solution.complete
        yield solution
    if not complete:
        yield from forward(search, root)


def _undoes(search: Search, solution: Solution, goals: tuple[Target, ...]) -> bool:
    """Whether a goal held after a motion plan of `solution` fails after a later one."""
    held: set[Target] = set()
    for motion in solution.node.motion_plans():
        now = {g for g in goals if search.satisfied(motion.final, g)}
        if held - now:
            return True
        held |= now
    return False


def _root(
    search: Search, state: State, goals: tuple[Target, ...], budget: int
) -> Focus:
    """The top problem with `budget` motion plans, a new node."""
    return Focus(
        state, goals, Role.TOP, frozenset(), budget, True, (), search.new_node(), None
    )


def _status(
    limit: str | None, complete: list[Solution], partial: list[Solution]
) -> PlanStatus:
    """How the search ended: a limit, complete plans, partial ones, or none."""
    if limit is not None:
        return PlanStatus.LIMIT_REACHED
    if complete:
        return PlanStatus.SOLVED
    return PlanStatus.PARTIAL if partial else PlanStatus.NO_PLAN


def _solve(search: Search, focus: Focus) -> Iterator[Solution]:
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
        yield Solution(node, focus.achieved, 0, True)
        return
    reason = search.skipped(focus)
    if reason is not None:
        search.report(focus, "failed", reason=reason)
        return
    found = retrieved = False
    for intention, conditions in _candidates(search, focus):
        retrieved = True
        for solution in _try(search, focus, intention, conditions):
            found = True
            yield solution
    if not retrieved and _bridges(search, focus):
        for solution in _bridge(search, focus):
            found = True
            yield solution
    if not found:
        search.report(focus, "failed", reason="no candidate intention succeeded")


BRIDGE = "one forward step, then means-ends analysis again"


def _bridges(search: Search, focus: Focus) -> bool:
    """Whether a subproblem with nothing retrievable takes a forward step.

    Not the top problem (forward chaining searches it as a whole, `_top`),
    and no more steps in a row than ``forward-search-depth`` (0: never).
    """
    depth = search.problem.settings.forward_search_depth
    return focus.role is not Role.TOP and focus.bridged < depth


def _bridge(search: Search, focus: Focus) -> Iterator[Solution]:
    """One forward step from a subproblem nothing is retrieved for, then means-ends.

    Each intention that applies in the focus state (`pugu.forward.applicable`)
    is tried as the subproblem's motion plan; the right subproblem after it
    is searched by means-ends analysis again, so the search rejoins it as
    soon as a goal becomes retrievable (paper section 7).
    """
    search.report(focus, FORWARD, reason=f"{NOTHING_RETRIEVED}: {BRIDGE}")
    for intention in applicable(search, focus.state, focus):
        search.report(focus, "candidate", intention, role=FORWARD)
        yield from _after_down(search, focus, intention, None, bridged=True)


Candidate = tuple[Intention, tuple[Target, ...]]


def _candidates(search: Search, focus: Focus) -> Iterator[Candidate]:
    """The intentions retrieved for the unmet goals, in the search mode's order.

    The paper's order is the goals' order, then retrieval's. Utility-guided
    search tries first the intentions whose conditions hold, those whose
    motion plan leaves the fewest goals unmet first, then the best average
    utility; then those that need a down subproblem, in the paper's order;
    intentions whose motion plan does not reach the target go last.
    """
    found = (
        candidate
        for goal in focus.goals
        if not search.satisfied(focus.state, goal)
        for candidate in retrieve(search.problem, focus.state, goal, search.applicable)
    )
    if not search.problem.settings.utility_guided:
        yield from found
        return
    ranked = sorted(
        (_estimate(search, focus, candidate), index, candidate)
        for index, candidate in enumerate(found)
    )
    for _, _, candidate in ranked:
        yield candidate


def _estimate(
    search: Search, focus: Focus, candidate: Candidate
) -> tuple[int, int, float]:
    """How promising a candidate looks: its class, unmet goals, -average utility."""
    intention, conditions = candidate
    if focus.budget < 1:  # cut whatever it is: no motion plan needed
        return (1, 0, 0.0)
    if not all(search.satisfied(focus.state, c) for c in conditions):
        return (1, 0, 0.0)
    motion = search.motion(focus.state, intention, focus.achieved)
    if motion is None:
        return (2, 0, 0.0)
    left = search.remaining(motion.final, focus.goals)
    return (0, left, -motion.score)


def _child(
    search: Search,
    focus: Focus,
    state: State,
    goals: tuple[Target, ...],
    role: Role,
    achieved: frozenset[BeliefKey],
    budget: int,
    bridged: int = 0,
) -> Focus:
    ancestry = (frozenset(focus.goals), search.satisfied_keys(focus.state))
    return Focus(
        state,
        goals,
        role,
        achieved,
        budget,
        focus.partial_ok and role is Role.RIGHT,
        (*focus.ancestors, ancestry),
        search.new_node(),
        focus.node,
        bridged,
    )


def _try(
    search: Search, focus: Focus, intention: Intention, conditions: tuple[Target, ...]
) -> Iterator[Solution]:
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
    search: Search,
    focus: Focus,
    intention: Intention,
    down: Solution | None,
    bridged: bool = False,
) -> Iterator[Solution]:
    used = down.motion_plans if down else 0
    before = down.node.final if down else focus.state
    achieved = down.achieved if down else focus.achieved
    if used + 1 > focus.budget:
        search.cuts += 1
        search.report(focus, "failed", intention, "motion-plan limit")
        return
    motion = search.motion(before, intention, achieved)
    if motion is None:
        search.report(focus, "failed", intention, "motion plan did not reach target")
        return
    node = PlanNode(
        role=focus.role,
        initial=focus.state,
        goals=focus.goals,
        down=down.node if down else None,
        motion=motion,
        right=None,
        final=motion.final,
        forward=bridged,
    )
    if all(search.satisfied(motion.final, g) for g in focus.goals):
        search.report(focus, "solved", intention)
        yield Solution(node, motion.achieved_after, used + 1, True)
        return
    right = _child(
        search,
        focus,
        motion.final,
        focus.goals,
        Role.RIGHT,
        motion.achieved_after,
        focus.budget - used - 1,
        focus.bridged + 1 if bridged else 0,
    )
    found = False
    cuts = search.cuts
    for solution in _solve(search, right):
        found = True
        yield Solution(
            replace(node, right=solution.node, final=solution.node.final),
            solution.achieved,
            used + 1 + solution.motion_plans,
            solution.complete,
        )
    deeper = search.deeper and search.cuts > cuts  # a later pass goes on here
    if not found and focus.partial_ok and not deeper:
        yield Solution(node, motion.achieved_after, used + 1, False)
