"""One cycle of mental simulation (paper 4.2, 4.3): a `Step` and the next state.

A cycle scores the state with the motives, tests the primary target,
computes the intentions' controls, predicts the next state
(`pugu.prediction`) and infers its beliefs. There are two ways to run one,
with identical results:

* `Cycle`, prepared once per trajectory: the fused motives, concepts and
  processes (`pugu.kb.fusion`), the intentions' generated skills, thresholds
  and limits are looked up once. When every concept reads percepts only
  (simple strata) it infers with `pugu.succession`; otherwise it calls
  `pugu.infer`. `Cycle.of` is None when some rule has no generated code.
* `general_cycle`, which calls the engines' entry points (each tries its
  generated code, then the reference matcher) and reports every error where
  it arises.

`next_step` runs a cycle the first way when it can. Any exception there
replays the cycle the second way: a `Cycle` changes nothing it is given
until it returns.
"""

from __future__ import annotations

from collections.abc import Set
from dataclasses import dataclass

from pugu.faults import check_controls
from pugu.infer import infer
from pugu.kb.model import GeneratedRule
from pugu.kb.rulegen import Replay
from pugu.lang.syntax import MotiveKind
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import Changes, EntityAttr, Percepts, State
from pugu.prediction import Prediction, on_rows, predict
from pugu.processing import ActiveIntention, Found, Processing, add_controls
from pugu.settings import Settings
from pugu.succession import Succession
from pugu.trace.events import StateSimulated
from pugu.utility import UtilityEvent, score_state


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


def next_step(
    fast: Cycle | None,
    processing: Processing,
    state: State,
    index: int,
    target: Target,
    goals: Set[BeliefKey],
    done: set[BeliefKey],
    record: bool,
) -> tuple[Step, State | None]:
    """One cycle, by `fast` when given and it succeeds, else `general_cycle`."""
    if fast is not None:
        try:
            return fast.run(state, index, target, goals, done, record)
        except Exception:  # the general path gives the same or reports the error
            pass
    return general_cycle(processing, state, index, target, goals, done, record)


@dataclass(slots=True)
class Cycle:
    """One trajectory's cycle with its rules and settings looked up once."""

    processing: Processing
    motives: GeneratedRule
    skills: tuple[tuple[Intention, GeneratedRule], ...]
    succession: Succession | None  # None: infer with `pugu.infer`

    @staticmethod
    def of(processing: Processing) -> Cycle | None:
        """The prepared cycle, or None where only the general path can run."""
        problem = processing.problem
        kb = problem.kb
        skills = tuple((i, s.code) for i, s in processing.skills if s.code)
        fused = kb.fused
        if (
            fused.motives is None
            or fused.processes is None
            or len(skills) < len(processing.skills)
        ):
            return None
        succession = Succession.of(kb, problem.settings)
        return Cycle(processing, fused.motives, skills, succession)

    def run(
        self,
        state: State,
        index: int,
        target: Target,
        goals: Set[BeliefKey],
        done: set[BeliefKey],
        record: bool,
    ) -> tuple[Step, State | None]:
        """One cycle (as `general_cycle`); `done` changes only when it returns."""
        settings = self.processing.problem.settings
        threshold = settings.satisfaction_threshold
        achieved, utilities = self._score(state, index, threshold, goals, done)
        if _ends(state, index, target, settings):
            done.update(achieved)
            return Step(index, state, utilities, (), ()), None
        sums, active = self._controls(state, threshold)
        prediction = on_rows(self.processing, state, sums)
        if prediction is None:
            raise Replay  # the general path predicts this state
        step = _step(index, state, utilities, active, prediction, record)
        following = None
        if prediction.percepts is not None:
            following = self._infer(state, prediction.percepts, prediction.changes)
        done.update(achieved)
        return step, following

    def _score(
        self,
        state: State,
        index: int,
        threshold: float,
        goals: Set[BeliefKey],
        done: Set[BeliefKey],
    ) -> tuple[list[BeliefKey], tuple[UtilityEvent, ...]]:
        """The state's utilities and the goals it achieves (not yet in `done`)."""
        percepts, beliefs = state.percepts, state.beliefs
        motives = self.processing.problem.kb.motives
        found: list[list[tuple[tuple[str, ...], float]]] = [[] for _ in motives]
        self.motives(
            percepts.rows.get,
            percepts.tables.get,
            beliefs.by_key.get,
            beliefs.by_predicate.get,
            threshold,
            [group.append for group in found],
        )
        achieved: list[BeliefKey] = []
        events: list[UtilityEvent] = []
        for motive, values in zip(motives, found, strict=True):
            for ids, value in values:
                key = (motive.head.predicate, ids)
                if motive.kind is MotiveKind.ACHIEVEMENT:
                    if key not in goals or key in done or key in achieved:
                        continue
                    achieved.append(key)
                events.append(UtilityEvent(index, motive.name, key, value, motive.kind))
        return achieved, tuple(events)

    def _controls(
        self, state: State, threshold: float
    ) -> tuple[dict[EntityAttr, float], tuple[ActiveIntention, ...]]:
        """Summed (uncapped) control values and the intentions that applied."""
        percepts, beliefs = state.percepts, state.beliefs
        rows, tables = percepts.rows.get, percepts.tables.get
        key, predicate = beliefs.by_key.get, beliefs.by_predicate.get
        sums: dict[EntityAttr, float] = {}
        active: list[ActiveIntention] = []
        for intention, code in self.skills:
            found: Found | None = code(
                rows, tables, key, predicate, threshold, *intention.args
            )
            if found is not None:
                add_controls(intention, found, sums, active)
        check_controls(sums, active)
        return sums, tuple(active)

    def _infer(
        self, state: State, percepts: Percepts, changes: Changes | None
    ) -> State:
        """The next state: by the fused concepts when they are all simple."""
        if self.succession is not None and changes is not None:
            return self.succession.next(state, percepts, changes)
        problem = self.processing.problem
        kb, settings = problem.kb, problem.settings
        return infer(kb, percepts, settings, since=state, changes=changes)
