"""One cycle of mental simulation (paper 4.2, 4.3): a `Step` and the next state.

A cycle scores the state with the motives, tests the primary target,
computes the intentions' controls, predicts the next state
(`pugu.prediction`) and infers its beliefs; the next state carries what
PID skills' intentions remember (`pugu.pid`). `reference_cycle` does that by
the reference engines, which report every error where it arises.

`cycles` is the door to the fast tier for a simulated run: it runs cycles
in the knowledge base's generated loop (`pugu.fast.simulation.Runner`) and
a cycle the fast tier declines by `reference_cycle`, then starts the loop
again from the state after it. The two give identical steps.
"""

from __future__ import annotations

from collections.abc import Iterator, Set
from functools import partial

from pugu.fast.decline import Decline, decline_sampled
from pugu.fast.simulation import Runner
from pugu.faults import check_controls
from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Target
from pugu.mind.state import Changes, Percepts, State
from pugu.mind.steps import ActiveIntention, UtilityEvent
from pugu.mind.steps import Step as Step  # engines use it here
from pugu.pid import remembered
from pugu.prediction import Prediction, predict
from pugu.processing import Processing
from pugu.settings import Settings
from pugu.utility import score_state


def reference_cycle(
    processing: Processing,
    state: State,
    index: int,
    target: Target,
    goals: Set[BeliefKey],
    done: set[BeliefKey],
    record: bool,
) -> tuple[Step, State | None]:
    """One cycle by the reference engines; the next state is None at the end."""
    problem = processing.problem
    settings = problem.settings
    threshold = settings.satisfaction_threshold
    utilities = tuple(score_state(problem.kb, state, index, threshold, goals, done))
    if _ends(state, index, target, settings):
        return Step(index, state, utilities, (), ()), None
    sums, active = processing.controls(_seen(processing, state))
    check_controls(sums, active)
    prediction = predict(processing, state, sums)
    step = _step(index, state, utilities, active, prediction, record)
    sampler = processing.sampler
    if sampler is not None and sampler.waits(prediction.percepts is None):
        return step, state  # a sampled agent perceives again before it stops
    if prediction.percepts is None:
        return step, None
    after = infer(problem.kb, prediction.percepts, settings, since=state)
    memory = remembered(active, sums, processing.caps)
    return step, State(after.percepts, after.beliefs, memory) if memory else after


def _seen(processing: Processing, state: State) -> State:
    """The state controls follow: in a sampled future, perceived with noise.

    What PID intentions remember stays with it (the agent's own memory is
    not perceived).
    """
    sampler = processing.sampler
    if sampler is None or not sampler.perceives:
        return state
    problem = processing.problem
    seen = infer(problem.kb, sampler.seen(state.percepts), problem.settings)
    return State(seen.percepts, seen.beliefs, state.memory) if state.memory else seen


def _ends(state: State, index: int, target: Target, settings: Settings) -> bool:
    """Whether the simulation stops at this state: target reached, or step limit."""
    threshold = settings.satisfaction_threshold
    reached = state.satisfied(target.key, threshold, target.negated)
    return reached or index + 1 >= settings.step_limit


def _step(
    index: int,
    state: State,
    utilities: tuple[UtilityEvent, ...],
    active: tuple[ActiveIntention, ...],
    prediction: Prediction,
    record: bool,
) -> Step:
    """The step record; controls and changes, sorted, only when `record`."""
    written = tuple(sorted(prediction.written.items())) if record else ()
    deltas = tuple(sorted(prediction.deltas.items())) if record else ()
    return Step(index, state, utilities, active, written, deltas)


def cycles(
    processing: Processing,
    state: State,
    index: int,
    target: Target,
    goals: Set[BeliefKey],
    done: set[BeliefKey],
    record: bool,
) -> Iterator[Step]:
    """Every cycle from `state` (at step `index`) to the end of the simulation.

    Cycles run in the fast tier's loop while it takes them; a cycle it
    declines is run by `reference_cycle`, and the loop starts again from
    the state after it, unless it declined the first cycle of its last
    `GIVE_UP` starts (a trajectory that keeps needing the reference then
    stays on it).
    """
    fast = runner(processing)
    current: State | None = state
    misses = 0
    while current is not None:
        if fast is not None:
            start = index
            try:
                for step, after in fast.run(
                    current, index, target, goals, done, record
                ):
                    yield step
                    current, index = after, index + 1
                return
            except Decline:
                misses = misses + 1 if index == start else 0
                fast = None if misses >= GIVE_UP else fast
        assert current is not None  # the loop ends after its last cycle
        step, current = reference_cycle(
            processing, current, index, target, goals, done, record
        )
        yield step
        index += 1


def runner(processing: Processing) -> Runner | None:
    """The fast tier's loop for these intentions, or None where it declines."""
    problem = processing.problem
    try:
        decline_sampled(processing.sampler is not None)
        return Runner.of(
            problem, processing.skills, processing.caps, partial(_infer, problem)
        )
    except Decline:
        return None


def _infer(
    problem: Problem, percepts: Percepts, since: State, changes: Changes
) -> State:
    """The next state's beliefs by the door of the belief closure."""
    return infer(problem.kb, percepts, problem.settings, since=since, changes=changes)


GIVE_UP = 3
"""Starts of the loop in a row that fail at once before a trajectory stops trying."""
