"""One cycle of mental simulation (paper 4.2, 4.3): a `Step` and the next state.

A cycle scores the state with the motives, tests the primary target,
computes the intentions' controls, predicts the next state
(`pugu.prediction`) and infers its beliefs. There are two ways to run
cycles, with identical results:

* `Loop`: the knowledge base's generated simulation loop (`pugu.kb.loop`),
  which runs cycle after cycle in one generator with every rule inlined
  but the skills. `Loop.of` is None when some rule has no generated code.
* `general_cycle`, which calls the engines' entry points (each tries its
  generated code, then the reference matcher) and reports every error where
  it arises.

`cycles` runs the loop when it can. Any exception there replays that
cycle the second way (the loop changes nothing it is given until it yields
a cycle) and starts the loop again from the state after it.
"""

from __future__ import annotations

from collections.abc import Iterator, Set
from dataclasses import dataclass
from functools import partial
from typing import NamedTuple

from pugu.faults import check_controls
from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.kb.model import GeneratedRule
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import Changes, EntityAttr, Percepts, State, new_beliefs
from pugu.prediction import Prediction, predict
from pugu.processing import ActiveIntention, Processing
from pugu.settings import Settings
from pugu.trace.events import StateSimulated
from pugu.utility import UtilityEvent, score_state


class Step(NamedTuple):
    """One simulated cycle: the state, its utilities and what the agent did."""

    index: int  # type: ignore[assignment]  # the step's number, not tuple.index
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


def general_cycle(
    processing: Processing,
    state: State,
    index: int,
    target: Target,
    goals: Set[BeliefKey],
    done: set[BeliefKey],
    record: bool,
) -> tuple[Step, State | None]:
    """One cycle by the engines' entry points; the next state is None at the end."""
    problem = processing.problem
    settings = problem.settings
    threshold = settings.satisfaction_threshold
    utilities = tuple(score_state(problem.kb, state, index, threshold, goals, done))
    if _ends(state, index, target, settings):
        return Step(index, state, utilities, (), ()), None
    sums, active = processing.controls(state)
    check_controls(sums, active)
    prediction = predict(processing, state, sums)
    step = _step(index, state, utilities, active, prediction, record)
    if prediction.percepts is None:
        return step, None
    changes = prediction.changes
    final = prediction.percepts
    return step, infer(problem.kb, final, settings, since=state, changes=changes)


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

    Cycles run in the generated loop (`Loop`) when the knowledge has one;
    a cycle it cannot finish is replayed by `general_cycle`, and the loop
    starts again from the state after it, unless it could not finish the
    first cycle of its last `GIVE_UP` starts (a trajectory that keeps
    needing the general path then stays on it).
    """
    loop = Loop.of(processing)
    current: State | None = state
    misses = 0
    while current is not None:
        if loop is not None:
            start = index
            try:
                run = loop.run(current, index, target, goals, done, record)
                for step, after in run:
                    yield step
                    current, index = after, index + 1
                return
            except Exception:  # the general path gives the same or reports the error
                misses = misses + 1 if index == start else 0
                loop = None if misses >= GIVE_UP else loop
        assert current is not None  # the loop ends after its last cycle
        step, current = general_cycle(
            processing, current, index, target, goals, done, record
        )
        yield step
        index += 1


GIVE_UP = 3
"""Starts of the loop in a row that fail at once before a trajectory stops trying."""


@dataclass(frozen=True, slots=True)
class Loop:
    """The generated simulation loop (`pugu.kb.loop`) for one trajectory."""

    processing: Processing
    code: GeneratedRule
    skills: tuple[tuple[Intention, GeneratedRule], ...]  # bound to their args

    @staticmethod
    def of(processing: Processing) -> Loop | None:
        """The loop, or None where only the general path can run."""
        code = processing.problem.kb.fused.loop.get()
        pairs = zip(processing.skills, processing.bound, strict=True)
        skills = tuple((i, skill) for (i, _), skill in pairs if skill is not None)
        if code is None or len(skills) < len(processing.bound):
            return None
        return Loop(processing, code, skills)

    def run(
        self,
        state: State,
        index: int,
        target: Target,
        goals: Set[BeliefKey],
        done: set[BeliefKey],
        record: bool,
    ) -> Iterator[tuple[Step, State | None]]:
        """The loop's cycles from `state`; `done` changes as each is yielded."""
        problem = self.processing.problem
        settings = problem.settings
        loop: Iterator[tuple[Step, State | None]] = self.code(
            state,
            index,
            settings.step_limit,
            target.key,
            target.negated,
            goals,
            done,
            record,
            self.skills,
            self.processing.caps,
            settings.satisfaction_threshold,
            settings.inference_threshold,
            settings.max_beliefs,
            partial(_infer, problem),
            _KIT,
        )
        return loop


_KIT = (
    Step,
    State,
    Percepts,
    new_beliefs,
    UtilityEvent,
    ActiveIntention,
    check_controls,
)
"""The records and the check the generated loop uses (`pugu.kb.loop.LOOP_ARGS`)."""


def _infer(
    problem: Problem, percepts: Percepts, since: State, changes: Changes
) -> State:
    """The next state of knowledge that is not all simple (`pugu.inference`)."""
    return infer(problem.kb, percepts, problem.settings, since=since, changes=changes)
