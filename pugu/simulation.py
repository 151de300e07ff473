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

from collections.abc import Iterable, Iterator, Sequence, Set
from dataclasses import field
from enum import StrEnum
from itertools import chain

from pugu.cycle import Step as Step  # re-exported: planners and faces use it
from pugu.cycle import cycles
from pugu.errors import PugError, PugEvaluationError
from pugu.faults import check_negative, check_utility
from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.lang.syntax import MotiveKind
from pugu.memory import CHECK_EVERY, check_memory
from pugu.mind.beliefs import BeliefKey, key_text
from pugu.mind.intentions import Intention, Target, ground_goal
from pugu.mind.state import Percepts, State
from pugu.processing import Processing
from pugu.records import record
from pugu.sampling import Sampler, SampleStats
from pugu.trace.events import SimulationFinished, TraceLevel
from pugu.trace.tracer import NullTracer, Tracer, wants
from pugu.utility import UtilityEvent


class Ending(StrEnum):
    """Why a simulation stopped."""

    SATISFIED = "satisfied"
    STEP_LIMIT = "step_limit"
    STILL = "no_change"


@record(kw_only=True)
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
    trajectory: tuple[Step, ...] = field(default=(), compare=False, repr=False)
    """Every step (controls and changes only when it was traced)."""
    samples: SampleStats | None = field(default=None, compare=False, repr=False)
    """With ``plan-samples`` set: what the sampled futures of this run say."""

    @property
    def score(self) -> float:
        """What planners compare: the sampled score, else the average utility."""
        return self.average_utility if self.samples is None else self.samples.score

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
    return _steps(problem, start, intentions, target, achieved, record=True)


def _steps(
    problem: Problem,
    start: Percepts,
    intentions: Sequence[Intention],
    target: Target,
    achieved: Set[BeliefKey],
    *,
    record: bool,
    resume: tuple[State, int] | None = None,
    sampler: Sampler | None = None,
) -> Iterator[Step]:
    """The steps; without `record`, a step's controls and changes are left empty.

    `resume` starts from an inferred state at a step index instead of from
    `start` (`achieved` then holds what was achieved before that step).
    With `sampler`, the run is one sampled future (`pugu.sampling`).
    """
    goals = frozenset(g.key for g in problem_goals(problem))
    done = set(achieved)
    processing = Processing.of(problem, intentions, sampler)
    index = 0 if resume is None else resume[1]
    try:
        if resume is None:
            state = infer(problem.kb, start, problem.settings)
        else:
            state = resume[0]
        limit = problem.settings.memory_limit
        for step in cycles(processing, state, index, target, goals, done, record):
            yield step
            index += 1
            if index % CHECK_EVERY == 0:  # never within the default step-limit
                check_memory(
                    limit, f"at step {index} of simulating {_text(intentions)}"
                )
    except PugEvaluationError as error:
        raise PugEvaluationError(
            f"{error.message} (at step {index} of simulating {_text(intentions)})",
            error.span,
        ) from None


def sampled_trajectory(
    problem: Problem,
    start: Percepts,
    intentions: Sequence[Intention],
    target: Target,
    index: int,
    achieved: Set[BeliefKey] = frozenset(),
) -> Iterator[Step]:
    """Every step of sampled future `index` (seeded by ``plan-seed``), lazily."""
    sampler = Sampler(problem.settings, index)
    begin = sampler.perceived(start)
    return _steps(
        problem, begin, intentions, target, achieved, record=True, sampler=sampler
    )


def sample_futures(
    problem: Problem,
    start: Percepts,
    intentions: Sequence[Intention],
    target: Target,
    achieved: Set[BeliefKey] = frozenset(),
) -> SampleStats:
    """The ``plan-samples`` sampled futures of a run, summarised."""
    averages: list[float] = []
    utilities: list[float] = []
    steps: list[int] = []
    reached: list[bool] = []
    costly: list[frozenset[str]] = []
    first: dict[BeliefKey, int] = {}
    for index in range(problem.settings.plan_samples):
        sampler = Sampler(problem.settings, index)
        begin = sampler.perceived(start)
        run = summarize(
            problem,
            _steps(
                problem,
                begin,
                intentions,
                target,
                achieved,
                record=False,
                sampler=sampler,
            ),
            start,
            intentions,
            target,
            achieved,
        )
        averages.append(run.average_utility)
        utilities.append(run.utility)
        steps.append(run.steps)
        reached.append(run.satisfied)
        for event in run.negative:
            first[event.key] = min(first.get(event.key, event.step), event.step)
        costly.append(frozenset(key_text(e.key) for e in run.negative))
    return SampleStats(
        averages=tuple(averages),
        utilities=tuple(utilities),
        steps=tuple(steps),
        reached=tuple(reached),
        costly=tuple(costly),
        sources=tuple(sorted(first.items(), key=lambda pair: (pair[1], pair[0]))),
        risk=problem.settings.plan_risk,
    )


def _text(intentions: Sequence[Intention]) -> str:
    return " ".join(i.text() for i in intentions)


def problem_goals(problem: Problem) -> tuple[Target, ...]:
    """The problem's top-level goals as targets."""
    return tuple(ground_goal(g) for g in problem.goals)


@record
class Shared:
    """The steps a run shares with an earlier one (see `shared_with`).

    The run's first steps are `steps`; then, unless `resume` is None (the
    two runs end alike), it goes on from `resume`, the earlier run's state
    at the first step it does not share.
    """

    steps: tuple[Step, ...]
    resume: State | None


def shared_with(
    problem: Problem, base: Simulation, steps: Sequence[Step], added: Intention
) -> Shared:
    """What a run of `base`'s intentions plus `added` shares with `base`.

    `steps` are `base`'s steps (its `trajectory`).

    Until `added`'s skill first applies in a state, the intentions that act
    are the same, in the same order, so every step is the same. A run that
    ended satisfied or at the step limit ends at the same step whatever
    `added` would do there. Both runs must be traced alike (a step records
    its controls and changes only when traced).
    """
    processing = Processing.of(problem, (added,))
    for index, step in enumerate(steps):
        if index == len(steps) - 1 and base.ending is not Ending.STILL:
            break
        try:
            applies = bool(processing.controls(step.state)[1])
        except PugError:  # the run itself reports it, at this step
            applies = True
        if applies:
            return Shared(tuple(steps[:index]), step.state)
    return Shared(tuple(steps), None)


def simulate(
    problem: Problem,
    start: Percepts,
    intentions: Sequence[Intention],
    target: Target,
    achieved: Set[BeliefKey] = frozenset(),
    tracer: Tracer | None = None,
    number: int = 0,
    shared: Shared | None = None,
) -> Simulation:
    """Run the simulation and keep what a motion plan needs.

    With an active `tracer`, every step is reported as a `StateSimulated`
    event and the end as a `SimulationFinished` event, both carrying
    `number` to tell simulations apart. With `shared`, the steps another run
    shares with this one are taken from it instead of simulated again.
    """
    record = tracer is not None and wants(tracer, TraceLevel.ALL)
    steps: Iterable[Step]
    if shared is None:
        steps = _steps(problem, start, intentions, target, achieved, record=record)
    else:
        steps = shared.steps
        if shared.resume is not None:
            done = set(achieved) | {
                e.key
                for step in shared.steps
                for e in step.utilities
                if e.kind is MotiveKind.ACHIEVEMENT
            }
            resume = (shared.resume, len(shared.steps))
            rest = _steps(
                problem, start, intentions, target, done, record=record, resume=resume
            )
            steps = chain(shared.steps, rest)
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
    states = wants(tracer, TraceLevel.ALL)
    utility = 0.0
    negative: list[UtilityEvent] = []
    done = set(achieved)
    kept: list[Step] = []
    for step in steps:
        kept.append(step)
        for event in step.utilities:
            utility += event.value
            check_utility(utility, event)
            if event.kind is MotiveKind.ACHIEVEMENT:
                done.add(event.key)
            if event.value < 0:
                negative.append(event)
        if states:
            tracer.emit(step.event(number))
    assert kept, "a trajectory always holds its start state"
    check_negative(negative, f"in simulating {_text(intentions)}")
    last = kept[-1]
    result = Simulation(
        start=start,
        intentions=tuple(intentions),
        target=target,
        steps=len(kept),
        ending=_ending(problem, last, target),
        utility=utility,
        negative=tuple(negative),
        final=last.state,
        achieved=frozenset(done),
        trajectory=tuple(kept),
    )
    if wants(tracer, TraceLevel.SIM):
        tracer.emit(result.event(number))
    return result


def _ending(problem: Problem, last: Step, target: Target) -> Ending:
    threshold = problem.settings.satisfaction_threshold
    if last.state.satisfied(target.key, threshold, target.negated):
        return Ending.SATISFIED
    if last.index + 1 == problem.settings.step_limit:
        return Ending.STEP_LIMIT
    return Ending.STILL
