"""Forward chaining (paper section 7): the task planner's fallback search.

When means-ends analysis finds no complete plan for the top problem, the
planner falls back, as earlier versions of PUG did, on forward search over
the intentions that apply in a state: skills whose elements, belief
conditions and tests all match it, bound to the entities they match. Each
step is a motion plan checked by mental simulation (`pugu.motion`), so a
step that does not reach its skill's target is no step.

The search is breadth first over states, one motion plan deeper at a time
(`Forward`, which utility-guided search deepens in step with means-ends
analysis), bounded in motion plans by the ``forward-search-depth`` setting
and by the problem's budget. A state is known by its satisfied beliefs (as
the means-ends search's state loops are); each is reached once, by the
fewest motion plans. From a state, the steps tried are the intentions
means-ends analysis leads to that apply there (`helpful`: retrieved for an
unmet goal, or for an unmet condition of what was retrieved, and so on,
with every condition holding), which lets the search interleave goals that
means-ends analysis takes one at a time; when there are none, every
intention that applies (those for a goal first). A state where every
goal holds is a solution, given as the chain of its motion plans (each a
right subproblem of the one before).

Entry points: `forward` (every layer), `Forward` (layer by layer).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

from pugu.match import Scene, match_rule
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.state import State
from pugu.plans import MotionPlan, PlanNode, Role
from pugu.records import record
from pugu.retrieval import bound, retrieve
from pugu.search import Focus, Search, Solution


@record
class _Reached:
    """A state forward search reached, and the motion plans that lead to it."""

    state: State
    achieved: frozenset[BeliefKey]
    motions: tuple[MotionPlan, ...]


NO_PLAN = "means-ends analysis found no complete plan"
UNDOES = "means-ends analysis's first plan undoes a goal it achieved"
NOTHING_RETRIEVED = "no skill is retrieved for an unmet goal"


def forward(search: Search, focus: Focus, why: str = NO_PLAN) -> Iterator[Solution]:
    """Plans for `focus`'s goals by forward search from its state, shortest first."""
    chaining = Forward(search, focus, why)
    while chaining.open:
        yield from chaining.deeper(focus)


class Forward:
    """Forward chaining from one focus problem, one motion plan deeper at a time.

    Breadth first: `deeper` tries every applicable intention from each state
    reached by the last layer's motion plans, and yields the solutions with
    one motion plan more; a state (known by its satisfied beliefs) is
    reached once, by the fewest motion plans, except that a state where the
    goals hold may be reached by every path (each a plan). Within a layer,
    states are taken in the order found.
    """

    def __init__(self, search: Search, focus: Focus, why: str = NO_PLAN) -> None:
        self.search = search
        self.focus = focus
        self.why = why
        self.limit = min(search.problem.settings.forward_search_depth, focus.budget)
        self.layer = [_Reached(focus.state, focus.achieved, ())]
        self.seen = {search.satisfied_keys(focus.state)}
        self.depth = 0

    @property
    def open(self) -> bool:
        """Whether a deeper layer may still hold solutions."""
        return bool(self.layer) and self.depth < self.limit

    def deeper(self, node: Focus) -> Iterator[Solution]:
        """The solutions with one motion plan more, reported under `node`."""
        self.depth += 1
        step = f"forward-chaining search, step {self.depth} of at most {self.limit}"
        if self.depth == 1:
            step = f"{self.why}: {step}"
        self.search.report(node, FORWARD, reason=step)
        layer, self.layer = self.layer, []
        for reached in layer:
            for after, solved in self._steps(reached, node):
                if solved:
                    yield _solution(self.focus, after)
                else:
                    self.layer.append(after)

    def _steps(self, reached: _Reached, node: Focus) -> Iterator[tuple[_Reached, bool]]:
        """The states one motion plan from `reached` not reached before.

        Each with whether the goals hold there.
        """
        search, focus = self.search, self.focus
        state = reached.state
        tried = helpful(search, state, focus) or applicable(search, state, focus)
        for intention in tried:
            step = _step(search, node, reached, intention)
            motion = search.motion(reached.state, intention, reached.achieved)
            if motion is None:
                search.report(step, "failed", intention, UNREACHED, role=FORWARD)
                continue
            solved = search.remaining(motion.final, focus.goals) == 0
            if solved:
                search.report(step, "solved", intention, role=FORWARD)
            else:
                key = search.satisfied_keys(motion.final)
                if key in self.seen:
                    search.report(step, "failed", intention, SEEN, role=FORWARD)
                    continue
                self.seen.add(key)
            after = (*reached.motions, motion)
            yield _Reached(motion.final, motion.achieved_after, after), solved


def helpful(search: Search, state: State, focus: Focus) -> list[Intention]:
    """The intentions means-ends analysis leads to that apply in `state` now.

    Retrieval for each unmet goal, then for each unmet condition of what it
    retrieved, and so on (each goal once): the intentions retrieved whose
    conditions all hold, in the order found.
    """
    found: list[Intention] = []
    asked: set[Target] = set()
    pending = [g for g in focus.goals if not search.satisfied(state, g)]
    while pending:
        goal = pending.pop(0)
        if goal in asked:
            continue
        asked.add(goal)
        for intention, conditions in retrieve(
            search.problem, state, goal, search.applicable
        ):
            unmet = [c for c in conditions if not search.satisfied(state, c)]
            if unmet:
                pending += unmet
            elif intention not in found:
                found.append(intention)
    return found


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
        for intention, _ in bound(skill, match_rule(skill.rule, scene)):
            target = target_of(skill, intention.args)
            if not search.satisfied(state, target):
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
SEEN = "state loop: its satisfied beliefs were reached before"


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
