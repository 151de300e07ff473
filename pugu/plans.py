"""Plan records (paper 3.2): motion plans, task plans and planning results.

A `MotionPlan` keeps what the paper says it keeps: the initial state, the
target, the primary and supporting intentions, the number of steps, the
utility sum, the final state and the negative-utility sources; its
trajectory is regenerated on demand. A `TaskPlan` is an AND tree of
`PlanNode` records (problem, optional down subplan, motion plan, optional
right subplan). `PlanResult` says how the search ended with a `PlanStatus`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import field
from enum import StrEnum

from pugu import display
from pugu.kb.load import Problem
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import State
from pugu.records import record
from pugu.sampling import SampleStats, combined
from pugu.simulation import Simulation, Step, trajectory
from pugu.utility import UtilityEvent


@record(kw_only=True)
class MotionPlan:
    """A set of intentions for one target, with its simulated outcome."""

    start: State
    target: Target
    primary: Intention
    supporting: tuple[Intention, ...]
    steps: int
    utility: float
    final: State
    negative: tuple[UtilityEvent, ...]
    achieved_before: frozenset[BeliefKey]
    achieved_after: frozenset[BeliefKey]
    samples: SampleStats | None = field(default=None, compare=False, repr=False)
    """With ``plan-samples`` set: what its sampled futures say."""

    @property
    def intentions(self) -> tuple[Intention, ...]:
        """The primary intention first, then the supporting ones."""
        return (self.primary, *self.supporting)

    @property
    def average_utility(self) -> float:
        """Utility per simulated state."""
        return self.utility / self.steps

    @property
    def score(self) -> float:
        """What planners compare: the sampled score, else the average utility."""
        return self.average_utility if self.samples is None else self.samples.score

    def trajectory(self, problem: Problem) -> Iterator[Step]:
        """Regenerate every step from the initial state and the intentions."""
        return trajectory(
            problem,
            self.start.percepts,
            self.intentions,
            self.target,
            self.achieved_before,
        )

    @staticmethod
    def of(
        simulation: Simulation, start: State, achieved: frozenset[BeliefKey]
    ) -> MotionPlan:
        """The motion plan a successful simulation describes."""
        primary, *supporting = simulation.intentions
        return MotionPlan(
            start=start,
            target=simulation.target,
            primary=primary,
            supporting=tuple(supporting),
            steps=simulation.steps,
            utility=simulation.utility,
            final=simulation.final,
            negative=simulation.negative,
            achieved_before=achieved,
            achieved_after=simulation.achieved,
            samples=simulation.samples,
        )


class Role(StrEnum):
    """Where a problem sits in a task plan."""

    TOP = "top"
    DOWN = "down"
    RIGHT = "right"


@record(kw_only=True)
class PlanNode:
    """One element of a task plan's AND tree (paper Table 3).

    `motion` is None for a problem whose goals already hold. `forward`
    tells a motion plan chosen by the forward-chaining fallback
    (`pugu.forward`), whose target need not be one of the goals, from one
    retrieved by means-ends analysis for a goal.
    """

    role: Role
    initial: State
    goals: tuple[Target, ...]
    down: PlanNode | None
    motion: MotionPlan | None
    right: PlanNode | None
    final: State
    forward: bool = False

    @property
    def before(self) -> State:
        """The state before the motion plan runs (after the down subplan)."""
        return self.down.final if self.down is not None else self.initial

    @property
    def after(self) -> State:
        """The state the motion plan produces."""
        return self.motion.final if self.motion is not None else self.before

    def motion_plans(self) -> tuple[MotionPlan, ...]:
        """Every motion plan in execution order: down, own, right."""
        down = self.down.motion_plans() if self.down else ()
        own = (self.motion,) if self.motion else ()
        right = self.right.motion_plans() if self.right else ()
        return (*down, *own, *right)


@record(kw_only=True)
class TaskPlan:
    """A task plan with its score and what holds at its end.

    `held` and `unmet` split the top-level goals by whether they hold in
    the plan's final state; `undone` are goals a motion plan achieved that
    no longer hold there; `negative_states` counts the simulated states
    with negative utility (each motion plan's, summed).
    """

    root: PlanNode
    utility: float
    steps: int
    complete: bool  # achieves every top-level goal
    held: tuple[Target, ...] = ()
    unmet: tuple[Target, ...] = ()
    undone: tuple[BeliefKey, ...] = ()
    negative_states: int = 0

    @property
    def average_utility(self) -> float:
        """Utility over the sum of motion-plan steps (paper section 5)."""
        return self.utility / self.steps if self.steps else 0.0

    @property
    def samples(self) -> SampleStats | None:
        """With ``plan-samples`` set, the plan's sampled futures (`combined`)."""
        parts = [m.samples for m in self.motion_plans]
        if not parts or any(p is None for p in parts):
            return None
        return combined([p for p in parts if p is not None])

    @property
    def score(self) -> float:
        """What ranking compares: the sampled score, else the average utility."""
        samples = self.samples
        return self.average_utility if samples is None else samples.score

    @property
    def motion_plans(self) -> tuple[MotionPlan, ...]:
        """Every motion plan in execution order."""
        return self.root.motion_plans()

    def __str__(self) -> str:
        return display.text("task_plan_text", self)

    def _repr_html_(self) -> str:
        return display.html("task_plan_html", self)

    def _repr_pretty_(self, printer: object, cycle: bool) -> None:
        display.pretty(printer, "task_plan_text", self)


class PlanStatus(StrEnum):
    """How a task-planning run ended."""

    SOLVED = "solved"
    PARTIAL = "partial"
    NO_PLAN = "no_plan"
    LIMIT_REACHED = "limit_reached"


@record(kw_only=True)
class SearchStats:
    """What a planning run cost; `seconds` is the only measured time."""

    nodes: int
    simulations: int
    simulated_states: int
    motion_plans: int
    seconds: float
    sampled_states: int = 0
    """States simulated in sampled futures (``plan-samples``), besides those."""


@record(kw_only=True)
class PlanResult:
    """The ranked plans a task-planning run found, and why it stopped."""

    status: PlanStatus
    plans: tuple[TaskPlan, ...]
    stats: SearchStats
    limit: str | None = None  # which limit stopped the search, if one did

    def __str__(self) -> str:
        return display.text("plan_result_text", self)

    def _repr_html_(self) -> str:
        return display.html("plan_result_html", self)

    def _repr_pretty_(self, printer: object, cycle: bool) -> None:
        display.pretty(printer, "plan_result_text", self)
