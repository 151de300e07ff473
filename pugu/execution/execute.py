"""The execution cycle (issue 8): perceive, infer, act, monitor and replan.

Teleoreactive execution of the best plan's motion plans in order. Each cycle
the agent perceives the world, infers beliefs, stops if every top-level goal
holds, moves on to the next motion plan when the current target is
satisfied, and otherwise runs the current intentions through state
processing and sends the capped controls to the world (PID intentions keep
their memory from cycle to cycle, as in mental simulation, and start afresh
with each motion plan and after replanning, `pugu.pid`). Monitoring compares
the perceived percepts with the predicted ones at the same cycle index
within the motion plan; when they diverge beyond the tolerance, or a
maintenance motive fires unexpectedly, or a motion plan runs past its
prediction, the agent replans from the perceived state.

Where the world gives its general true state (`true_state`), each cycle's
is kept and scored for violations (`pugu.execution.violations`). The
monitor is the rover's (`pugu.execution.monitoring.divergence` against
`Options.tolerance`) unless `Options.compare` names another, such as the
knowledge world's `pugu.execution.attributes.AttributeMonitor`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from pugu.execution.monitoring import (
    TOLERANCE,
    Divergence,
    divergence,
    unexpected_motive,
)
from pugu.execution.replanning import perceived_problem, plan_motions
from pugu.execution.violations import Violations
from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.lang.syntax import MotiveKind
from pugu.mind.pid import Memory
from pugu.mind.state import Percepts, State
from pugu.pid import remembered
from pugu.plans import MotionPlan
from pugu.processing import EntityAttr, Processing, initial_percepts
from pugu.simulation import Step, problem_goals
from pugu.trace.events import CycleExecuted, DivergenceFound, Replanned
from pugu.trace.tracer import NullTracer, Tracer
from pugu.utility import score_state
from pugu.world.environment import Environment, Truth, true_state_of

Motion = tuple[MotionPlan, tuple[Step, ...]]

PREDICTED = "predicted collision"
"""The reason given when the plan itself predicts a maintenance motive firing."""


@dataclass(frozen=True, slots=True, kw_only=True)
class Options:
    """Execution limits: cycles, replans, tolerance and slack past a prediction."""

    cycle_limit: int = 1000
    replan_limit: int = 50
    tolerance: float = TOLERANCE
    overrun: int = 20  # cycles a motion plan may run past its predicted steps
    retry: int = 3  # cycles before replanning a plan predicted to collide
    before_planning: Callable[[], None] | None = field(default=None, compare=False)
    """Called before each planning call (the first plan and every replan);
    the command line restarts its CPU-time safety net there."""
    compare: Callable[[Percepts, Percepts], Divergence | None] | None = field(
        default=None, compare=False
    )
    """The monitor: the divergence beyond tolerance of the perceived percepts
    from the predicted ones, or None; None here is the rover's monitor."""


@dataclass(frozen=True, slots=True, kw_only=True)
class Execution:
    """The outcome of one execution in a world."""

    success: bool
    cycles: int
    collisions: int
    replans: int
    path: tuple[Truth, ...] = field(repr=False)
    plans: tuple[tuple[tuple[Step, ...], ...], ...] = field(repr=False)
    """Each plan's predicted steps, motion plan by motion plan, the first first."""
    divergences: tuple[tuple[int, Divergence], ...] = ()
    violations: int = 0
    """Violation episodes in the true state (0 when the world gives none)."""
    states: tuple[Percepts, ...] = field(default=(), repr=False)
    """The world's true state at each cycle, when it gives one."""
    ending: str = ""
    """Why a run that did not succeed ended: `CYCLE_LIMIT`, `REPLAN_LIMIT` or
    `NO_PLAN` (empty on success)."""

    @property
    def clean(self) -> bool:
        """Success with no violation and no collision."""
        return self.success and self.violations == 0 and self.collisions == 0


@dataclass(slots=True)
class _Run:
    problem: Problem
    world: Environment
    options: Options
    tracer: Tracer
    motions: tuple[Motion, ...] = ()
    current: int = 0
    index: int = 0
    replans: int = 0
    since: int = 0  # cycles since the last planning attempt
    memory: Memory = ()  # what PID intentions remember (pugu.pid); reset on changes
    plans: list[tuple[tuple[Step, ...], ...]] = field(default_factory=list)
    divergences: list[tuple[int, Divergence]] = field(default_factory=list)

    def plan(self, percepts: Percepts | None, cycle: int = 0) -> None:
        """Plan from the problem's percepts, or from perceived ones."""
        problem = self.problem
        if percepts is not None:
            problem = perceived_problem(problem, percepts)
        if self.options.before_planning is not None:
            self.options.before_planning()
        self.motions = plan_motions(problem)[1]
        self.current = self.index = 0
        self.memory = ()
        self.plans.append(tuple(steps for _, steps in self.motions))
        if percepts is not None and self.tracer.active:
            texts = tuple(
                " ".join(i.text() for i in m.intentions) for m, _ in self.motions
            )
            self.tracer.emit(
                Replanned(cycle=cycle, replans=self.replans, motion_plans=texts)
            )


def execute(
    problem: Problem,
    world: Environment,
    options: Options = Options(),
    tracer: Tracer | None = None,
) -> Execution:
    """Execute `problem`'s best plan in `world` until its goals hold or a limit."""
    run = _Run(problem, world, options, tracer or NullTracer())
    run.plan(None)
    path = [world.truth()]
    truths = _Truths(problem, world)
    success = False
    ending = CYCLE_LIMIT
    cycle = 0
    while cycle < options.cycle_limit:
        state = _perceive(run)
        if _goals_hold(problem, state):
            success = True
            break
        if not _monitor(run, state, cycle):
            ending = REPLAN_LIMIT if run.motions else NO_PLAN
            break
        _act(run, state, cycle)
        path.append(world.truth())
        truths.note()
        cycle += 1
    return Execution(
        success=success,
        cycles=cycle,
        collisions=world.collisions,
        replans=run.replans,
        path=tuple(path),
        plans=tuple(run.plans),
        divergences=tuple(run.divergences),
        violations=truths.violations.episodes,
        states=tuple(truths.states),
        ending="" if success else ending,
    )


CYCLE_LIMIT = "cycle-limit"
"""The goals did not hold within the cycle limit."""
REPLAN_LIMIT = "replan-limit"
"""The plan diverged once more after the replanning limit was used up."""
NO_PLAN = "no-plan"
"""Planning from the perceived state found no plan."""


class _Truths:
    """The world's true states and the violations scored on them."""

    def __init__(self, problem: Problem, world: Environment) -> None:
        self.problem = problem
        self.world = world
        self.violations = Violations.of(problem)
        self.states: list[Percepts] = []
        self.note()

    def note(self) -> None:
        truth = true_state_of(self.world)
        if truth is not None:
            self.states.append(truth)
            self.violations.update(self.problem, truth)


def _perceive(run: _Run) -> State:
    """Perceive, fill unset control attributes with 0, infer beliefs."""
    problem = run.problem
    seen = run.world.percepts()
    filled = initial_percepts(perceived_problem(problem, seen))
    return infer(problem.kb, filled, problem.settings)


def _goals_hold(problem: Problem, state: State) -> bool:
    threshold = problem.settings.satisfaction_threshold
    return all(
        state.satisfied(g.key, threshold, g.negated) for g in problem_goals(problem)
    )


def _monitor(run: _Run, state: State, cycle: int) -> bool:
    """Advance past satisfied targets, replan on divergence; False to give up."""
    threshold = run.problem.settings.satisfaction_threshold
    while run.current < len(run.motions):
        target = run.motions[run.current][0].target
        if not state.satisfied(target.key, threshold, target.negated):
            break
        run.current += 1
        run.index = 0
        run.memory = ()  # the next motion plan's intentions start afresh
    found = _divergence(run, state)
    if found is None:
        return True
    run.divergences.append((cycle, found))
    if run.tracer.active:
        amount = None if math.isinf(found.amount) else found.amount
        event = DivergenceFound(
            cycle=cycle, amount=amount, reason=found.reason, entity=found.entity
        )
        run.tracer.emit(event)
    if run.replans >= run.options.replan_limit:
        return False
    kept = run.motions[run.current :], run.index
    run.since = 0
    if found.reason == PREDICTED:
        new = plan_motions(perceived_problem(run.problem, state.percepts))[1]
        if not _better(new, kept):
            return True  # no better plan yet: go on as planned
    run.replans += 1
    run.plan(state.percepts, cycle)
    return bool(run.motions)


def _divergence(run: _Run, state: State) -> Divergence | None:
    if run.current >= len(run.motions):
        return Divergence(float("inf"), "plan exhausted", "")
    steps = run.motions[run.current][1]
    if run.index >= len(steps) + run.options.overrun:
        return Divergence(float("inf"), "overrun", "")
    if run.index >= len(steps):
        return None
    if run.since >= run.options.retry and _collides(steps[run.index :]):
        return Divergence(math.inf, PREDICTED, "")
    predicted = steps[run.index]
    compare = run.options.compare
    if compare is not None:
        worst = compare(state.percepts, predicted.state.percepts)
        if worst is not None:
            return worst
    else:
        found = divergence(state.percepts, predicted.state.percepts)
        if found.beyond(run.options.tolerance):
            return found
    problem = run.problem
    events = score_state(
        problem.kb,
        state,
        run.index,
        problem.settings.satisfaction_threshold,
        frozenset(),
        set(),
    )
    return unexpected_motive(events, predicted.utilities)


def _collides(steps: tuple[Step, ...]) -> bool:
    """Whether a maintenance motive is predicted to fire in `steps`."""
    return _cost(steps) < 0


def _cost(steps: tuple[Step, ...]) -> float:
    """The predicted negative maintenance utility of `steps`."""
    return sum(
        e.value
        for step in steps
        for e in step.utilities
        if e.kind is MotiveKind.MAINTENANCE and e.value < 0
    )


def _better(new: tuple[Motion, ...], kept: tuple[tuple[Motion, ...], int]) -> bool:
    """Whether a new plan is predicted to cost less than the rest of the old one."""
    if not new:
        return False
    motions, index = kept
    return _cost(new[0][1]) > _cost(motions[0][1][index:])


def _act(run: _Run, state: State, cycle: int) -> None:
    """The current intentions' capped controls, sent to the world."""
    motion = run.motions[run.current][0]
    processing = Processing.of(run.problem, motion.intentions)
    remembering = State(state.percepts, state.beliefs, run.memory)
    sums, active = processing.controls(remembering)
    _, written = processing.write(state.percepts, sums)
    run.memory = remembered(active, sums, processing.caps)
    if run.tracer.active:
        run.tracer.emit(_cycle_event(run, state, cycle, written))
    run.world.act(written)
    run.index += 1
    run.since += 1


def _cycle_event(
    run: _Run, state: State, cycle: int, written: dict[EntityAttr, float]
) -> CycleExecuted:
    steps = run.motions[run.current][1]
    predicted = steps[run.index].state.percepts.items if run.index < len(steps) else ()
    return CycleExecuted(
        cycle=cycle,
        motion=run.current,
        step=run.index,
        percepts=tuple(p.to_json() for p in state.percepts.items),
        beliefs=tuple(b.to_json() for b in state.beliefs),
        controls=tuple(
            {"type": k, "id": i, "attribute": a, "value": v}
            for (k, i, a), v in sorted(written.items())
        ),
        predicted=tuple(p.to_json() for p in predicted),
    )
