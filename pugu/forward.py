"""Forward chaining (paper section 7): the task planner's fallback search.

When means-ends analysis finds no complete plan for the top problem, the
planner falls back, as earlier versions of PUG did, on forward search over
the intentions that apply in a state: skills whose elements, belief
conditions and tests all match it, bound to the entities they match. Each
step is a motion plan checked by mental simulation (`pugu.motion`), so a
step that does not reach its skill's target is no step.

The search is best first over states, bounded in motion plans by the
``forward-search-depth`` setting and by the problem's budget. A state is
known by its satisfied beliefs (as the means-ends search's state loops
are); each is reached once, by the fewest motion plans. Among the states
that are open, the one with the fewest motion plans plus unmet goals comes
first, then the fewest unmet goals, then the order found. Intentions whose
target is one of the goals are tried first (means-ends relevance guiding
the forward steps); a state where every goal holds is a solution, given as
the chain of its motion plans (each a right subproblem of the one before).

Entry point: `forward`.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterator
from dataclasses import replace

from pugu.match import Scene, match_rule
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, target_of
from pugu.mind.state import State
from pugu.plans import MotionPlan, PlanNode, Role
from pugu.records import record
from pugu.search import Focus, Search, Solution

Entry = tuple[int, int, int, "_Reached"]


@record
class _Reached:
    """A state forward search reached, and the motion plans that lead to it."""

    state: State
    achieved: frozenset[BeliefKey]
    motions: tuple[MotionPlan, ...]


def forward(search: Search, focus: Focus) -> Iterator[Solution]:
    """Plans for `focus`'s goals by forward search from its state, best first."""
    depth = min(search.problem.settings.forward_search_depth, focus.budget)
    if depth <= 0:
        return
    search.report(
        focus,
        FORWARD,
        reason="means-ends analysis found no complete plan: forward-chaining "
        f"search of at most {depth} motion plans",
    )
    start = _Reached(focus.state, focus.achieved, ())
    seen = {search.satisfied_keys(focus.state)}
    frontier: list[Entry] = []
    count = 0
    _push(frontier, search, focus, start, count)
    while frontier:
        reached = heapq.heappop(frontier)[3]
        if len(reached.motions) >= depth:
            continue
        for intention in applicable(search, reached.state, focus):
            step = _step(search, focus, reached, intention)
            motion = search.motion(reached.state, intention, reached.achieved)
            if motion is None:
                search.report(step, "failed", intention, UNREACHED, role=FORWARD)
                continue
            key = search.satisfied_keys(motion.final)
            if key in seen:
                continue
            seen.add(key)
            after = _Reached(
                motion.final, motion.achieved_after, (*reached.motions, motion)
            )
            if search.remaining(motion.final, focus.goals) == 0:
                search.report(step, "solved", intention, role=FORWARD)
                yield _solution(focus, after)
                continue
            count += 1
            _push(frontier, search, focus, after, count)


def _push(
    frontier: list[Entry], search: Search, focus: Focus, reached: _Reached, count: int
) -> None:
    """Open `reached`, ordered by motion plans plus unmet goals, then unmet goals."""
    left = search.remaining(reached.state, focus.goals)
    entry: Entry = (len(reached.motions) + left, left, count, reached)
    heapq.heappush(frontier, entry)


def applicable(search: Search, state: State, focus: Focus) -> list[Intention]:
    """The intentions that apply in `state`, those for a goal first.

    Each skill (in file order) with every parameter bound by matching its
    whole rule; intentions whose target already holds are left out.
    """
    problem = search.problem
    scene = Scene(
        state.percepts, state.beliefs, problem.settings.satisfaction_threshold
    )
    goals = {g.key for g in focus.goals if not search.satisfied(state, g)}
    relevant: list[Intention] = []
    others: list[Intention] = []
    for skill in problem.kb.skills:
        for match in match_rule(skill.rule, scene):
            args = tuple(str(match.get(p, "")) for p in skill.params)
            if "" in args:
                continue
            intention = Intention(skill.name, args)
            target = target_of(skill, args)
            if intention in relevant or intention in others:
                continue
            if search.satisfied(state, target):
                continue
            (relevant if target.key in goals else others).append(intention)
    return relevant + others


def _step(
    search: Search, focus: Focus, reached: _Reached, intention: Intention
) -> Focus:
    """A node of the search for trying `intention` from `reached`."""
    step = Focus(
        reached.state,
        focus.goals,
        Role.RIGHT,
        reached.achieved,
        focus.budget - len(reached.motions),
        False,
        (),
        search.new_node(),
        focus.node,
    )
    search.report(step, "candidate", intention, role=FORWARD)
    return step


FORWARD = "forward"
"""The role of a forward-chaining step in the trace."""

UNREACHED = "motion plan did not reach target"


def _solution(focus: Focus, reached: _Reached) -> Solution:
    """The chain of right subproblems `reached`'s motion plans form."""
    node: PlanNode | None = None
    for motion in reversed(reached.motions):
        node = PlanNode(
            role=Role.RIGHT,
            initial=motion.start,
            goals=focus.goals,
            down=None,
            motion=motion,
            right=node,
            final=reached.state,
            forward=True,
        )
    assert node is not None  # the focus's goals did not hold at its state
    return Solution(
        replace(node, role=focus.role), reached.achieved, len(reached.motions), True
    )
