"""Mental simulation (paper 4.2, 4.3): the trajectory a set of intentions produces.

From a start state and a set of intentions (the first is primary), each cycle
infers beliefs, scores the state with the motives, stops if the primary
target is satisfied, and otherwise runs state processing to predict the next
state. It also stops at the step limit, or when nothing changes (every delta
below 1e-12). Step 0 is the start state and ``steps`` counts every state,
the start included (33 and 65 in basic navigation). A trajectory is a pure
function of its start and intentions, so it can always be regenerated.

Entry points: `simulate` (the summary the planners keep) and `trajectory`
(every step, for display and output).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Sequence, Set
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, TypeVar

from pugu.errors import PugEvaluationError
from pugu.infer import infer
from pugu.kb.load import Problem
from pugu.lang.syntax import MotiveKind
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target, ground_goal
from pugu.mind.state import Percepts, State
from pugu.processing import (
    ActiveIntention,
    EntityAttr,
    apply_changes,
    compute_controls,
    process_changes,
    write_controls,
)
from pugu.trace.events import SimulationFinished, StateSimulated
from pugu.trace.tracer import NullTracer, Tracer
from pugu.utility import UtilityEvent, score_state

T = TypeVar("T")

STILL = 1e-12
"""Deltas below this in absolute value count as no change."""


class Ending(StrEnum):
    """Why a simulation stopped."""

    SATISFIED = "satisfied"
    STEP_LIMIT = "step_limit"
    STILL = "no_change"


@dataclass(frozen=True, slots=True)
class Step:
    """One simulated cycle: the state, its utilities and what the agent did."""

    index: int
    state: State
    utilities: tuple[UtilityEvent, ...]
    active: tuple[ActiveIntention, ...]
    controls: tuple[tuple[EntityAttr, float], ...]
    changes: tuple[tuple[EntityAttr, float], ...] = ()

    def event(self, simulation: int) -> StateSimulated:
        """This step as a trace event of simulation number `simulation`."""
        return StateSimulated(
            simulation=simulation,
            step=self.index,
            beliefs=tuple(b.to_json() for b in self.state.beliefs),
            active=tuple(
                {
                    "intention": a.intention.text(),
                    "mismatch": a.mismatch,
                    "controls": [_attr_json(k, v) for k, v in a.controls],
                }
                for a in self.active
            ),
            controls=tuple(_attr_json(k, v) for k, v in self.controls),
            changes=tuple(_attr_json(k, v) for k, v in self.changes),
            utilities=tuple(e.to_json() for e in self.utilities),
        )


def _attr_json(entity_attr: EntityAttr, value: float) -> dict[str, object]:
    kind, ident, attr = entity_attr
    return {"type": kind, "id": ident, "attribute": attr, "value": value}


@dataclass(frozen=True, slots=True, kw_only=True)
class Simulation:
    """The summary of a trajectory that motion plans keep (paper 3.2)."""

    start: Percepts
    intentions: tuple[Intention, ...]
    target: Target
    steps: int
    ending: Ending
    utility: float
    negative: tuple[UtilityEvent, ...]
    final: State
    achieved: frozenset[BeliefKey]

    @property
    def satisfied(self) -> bool:
        """Whether the primary target was reached."""
        return self.ending is Ending.SATISFIED

    @property
    def average_utility(self) -> float:
        """Utility per simulated state."""
        return self.utility / self.steps

    def event(self, number: int) -> SimulationFinished:
        """This simulation's summary as a trace event."""
        return SimulationFinished(
            simulation=number,
            intentions=tuple(i.text() for i in self.intentions),
            target=self.target.text(),
            steps=self.steps,
            ending=self.ending.value,
            utility=self.utility,
            average_utility=self.average_utility,
            negative_utility=tuple(e.to_json() for e in self.negative),
        )


def trajectory(
    problem: Problem,
    start: Percepts,
    intentions: Sequence[Intention],
    target: Target,
    achieved: Set[BeliefKey] = frozenset(),
) -> Iterator[Step]:
    """Every step of the simulation, lazily, from the start state to the end.

    An evaluation error on the way names the step and the intentions.
    """
    goals = frozenset(g.key for g in problem_goals(problem))
    done = set(achieved)
    state: State | None = _at_step(
        0, intentions, infer, problem.kb, start, problem.settings
    )
    index = 0
    while state is not None:
        step, state = _at_step(
            index,
            intentions,
            _cycle,
            problem,
            state,
            index,
            intentions,
            target,
            goals,
            done,
        )
        yield step
        index += 1


def _cycle(
    problem: Problem,
    state: State,
    index: int,
    intentions: Sequence[Intention],
    target: Target,
    goals: frozenset[BeliefKey],
    done: set[BeliefKey],
) -> tuple[Step, State | None]:
    """One cycle: score, test the target, act, predict; None when it ends."""
    settings = problem.settings
    threshold = settings.satisfaction_threshold
    utilities = tuple(score_state(problem.kb, state, index, threshold, goals, done))
    if state.satisfied(target.key, threshold, target.negated) or (
        index + 1 >= settings.step_limit
    ):
        return Step(index, state, utilities, (), ()), None
    sums, active = compute_controls(problem, state, intentions)
    percepts, written = write_controls(problem, state.percepts, sums)
    deltas = process_changes(problem, percepts, state)
    step = Step(
        index,
        state,
        utilities,
        active,
        tuple(sorted(written.items())),
        tuple(sorted(deltas.items())),
    )
    if all(abs(delta) < STILL for delta in deltas.values()):
        return step, None
    return step, infer(problem.kb, apply_changes(percepts, deltas), settings)


def _at_step(
    index: int,
    intentions: Sequence[Intention],
    function: Callable[..., T],
    *args: Any,
) -> T:
    """`function(*args)`, with the step named in any evaluation error."""
    try:
        return function(*args)
    except PugEvaluationError as error:
        where = " ".join(i.text() for i in intentions)
        raise PugEvaluationError(
            f"{error.message} (at step {index} of simulating {where})", error.span
        ) from None


def problem_goals(problem: Problem) -> tuple[Target, ...]:
    """The problem's top-level goals as targets."""
    return tuple(ground_goal(g) for g in problem.goals)


def simulate(
    problem: Problem,
    start: Percepts,
    intentions: Sequence[Intention],
    target: Target,
    achieved: Set[BeliefKey] = frozenset(),
    tracer: Tracer | None = None,
    number: int = 0,
) -> Simulation:
    """Run the simulation and keep what a motion plan needs.

    With an active `tracer`, every step is reported as a `StateSimulated`
    event and the end as a `SimulationFinished` event, both carrying
    `number` to tell simulations apart.
    """
    steps = trajectory(problem, start, intentions, target, achieved)
    return summarize(
        problem, steps, start, intentions, target, achieved, tracer, number
    )


def summarize(
    problem: Problem,
    steps: Iterable[Step],
    start: Percepts,
    intentions: Sequence[Intention],
    target: Target,
    achieved: Set[BeliefKey] = frozenset(),
    tracer: Tracer | None = None,
    number: int = 0,
) -> Simulation:
    """The `Simulation` summary of `steps`, tracing each step on the way."""
    tracer = tracer or NullTracer()
    count = 0
    utility = 0.0
    negative: list[UtilityEvent] = []
    last: Step | None = None
    done = set(achieved)
    for step in steps:
        count += 1
        for event in step.utilities:
            utility += event.value
            if event.kind is MotiveKind.ACHIEVEMENT:
                done.add(event.key)
            if event.value < 0:
                negative.append(event)
        last = step
        if tracer.active:
            tracer.emit(step.event(number))
    assert last is not None, "a trajectory always holds its start state"
    result = Simulation(
        start=start,
        intentions=tuple(intentions),
        target=target,
        steps=count,
        ending=_ending(problem, last, target),
        utility=utility,
        negative=tuple(negative),
        final=last.state,
        achieved=frozenset(done),
    )
    if tracer.active:
        tracer.emit(result.event(number))
    return result


def _ending(problem: Problem, last: Step, target: Target) -> Ending:
    threshold = problem.settings.satisfaction_threshold
    if last.state.satisfied(target.key, threshold, target.negated):
        return Ending.SATISFIED
    if last.index + 1 == problem.settings.step_limit:
        return Ending.STEP_LIMIT
    return Ending.STILL
