"""Motion planning (paper 4.2): greedy repair of a set of intentions.

Starting from the primary intention the task planner proposes, simulate;
take the sources of negative utility in step order (earliest first); for a
source belief, chain backward to skills whose target, or negated target,
matches it, bound to its entities, leaving out any whose target an intention
in the set already serves (so avoid-on-left and avoid-on-right never join on
one obstacle); simulate each candidate added to the set and keep the best.
Repeat until no source yields an improvement or the limit on supporting
intentions is reached. A candidate that never satisfies the primary target
loses; candidates compare by average utility, then fewer states, then skill
order in the knowledge file, then entity names. Within one planning call no
simulation runs twice (`Simulations` memoises them), and a candidate that
adds one intention to a set already simulated takes the steps before that
intention first applies from the earlier run (`pugu.simulation.shared_with`).

Entry points: `plan_motion`, `Simulations`.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from typing import Any

from pugu.kb.load import Problem
from pugu.kb.model import Skill
from pugu.mind.beliefs import BeliefKey, key_text
from pugu.mind.intentions import Intention, Target, target_of
from pugu.mind.state import Percepts, State
from pugu.plans import MotionPlan
from pugu.records import record
from pugu.sampling import SampleStats, trace_samples
from pugu.simulation import (
    Shared,
    Simulation,
    Step,
    sample_futures,
    shared_with,
    simulate,
)
from pugu.trace.events import MotionCandidate, MotionPlanned, source_summary
from pugu.trace.tracer import NullTracer, Tracer

SimKey = tuple[object, tuple[Intention, ...], Target, frozenset[BeliefKey]]


@dataclass
class Simulations:
    """Memoised mental simulation for one planning call, with counts."""

    problem: Problem
    tracer: Tracer = field(default_factory=NullTracer)
    runs: int = 0
    states: int = 0
    sampled: int = 0
    """States simulated in sampled futures (``plan-samples``)."""
    memo: dict[SimKey, Simulation] = field(default_factory=dict)
    trajectories: dict[SimKey, tuple[Step, ...]] = field(default_factory=dict)

    def run(
        self,
        start: State,
        intentions: tuple[Intention, ...],
        target: Target,
        achieved: frozenset[BeliefKey],
    ) -> Simulation:
        """The simulation of `intentions` from `start`, run at most once."""
        key: SimKey = (start.percepts, intentions, target, achieved)
        found = self.memo.get(key)
        if found is None:
            found = simulate(
                self.problem,
                start.percepts,
                intentions,
                target,
                achieved,
                self.tracer,
                self.runs,
                self._shared(key),
            )
            self._keep(key, found.trajectory)
            found = replace(found, trajectory=(), samples=self._samples(key))
            self.memo[key] = found
            self.runs += 1
            self.states += found.steps
            if found.samples is not None:
                self.sampled += sum(found.samples.steps)
        return found

    def _samples(self, key: SimKey) -> SampleStats | None:
        """The run's sampled futures, with ``plan-samples`` set."""
        if not self.problem.settings.plan_samples:
            return None
        start, intentions, target, achieved = key
        assert isinstance(start, Percepts)
        return sample_futures(self.problem, start, intentions, target, achieved)

    def forget(self) -> None:
        """Drop the steps kept for sharing (the summaries stay memoised)."""
        self.trajectories.clear()

    def _keep(self, key: SimKey, steps: tuple[Step, ...]) -> None:
        """Keep `steps` for sharing, dropping the least recently used beyond the bound.

        ``kept-trajectories`` bounds how many runs' steps are kept at once
        (each holds every state of its run); 0 keeps none, so nothing is
        shared.
        """
        bound = self.problem.settings.kept_trajectories
        if bound == 0:
            return
        kept = self.trajectories
        kept[key] = steps
        while len(kept) > bound:
            del kept[next(iter(kept))]

    def _shared(self, key: SimKey) -> Shared | None:
        """The most steps a run of `key` shares with a run kept for sharing.

        The runs considered have one supporting intention fewer: the set a
        motion-plan candidate extends.
        """
        start, intentions, target, achieved = key
        best: Shared | None = None
        for index in range(1, len(intentions)):
            others = (*intentions[:index], *intentions[index + 1 :])
            fewer: SimKey = (start, others, target, achieved)
            steps = self.trajectories.pop(fewer, None)
            if steps is not None:
                self.trajectories[fewer] = steps  # the most recently used now
            if steps:
                base = self.memo[fewer]
                shared = shared_with(self.problem, base, steps, intentions[index])
                if best is None or len(shared.steps) > len(best.steps):
                    best = shared
        return best if best is not None and best.steps else None


def _order(problem: Problem, intention: Intention) -> tuple[int, tuple[str, ...]]:
    skill = problem.kb.skill(intention.skill)
    return (skill.rule.order if skill else -1, intention.args)


def _target(problem: Problem, intention: Intention) -> Target:
    skill = problem.kb.skill(intention.skill)
    assert skill is not None
    return target_of(skill, intention.args)


def candidates(
    problem: Problem, source: BeliefKey, current: tuple[Intention, ...]
) -> Iterator[Intention]:
    """Skills whose (negated) target matches `source`, bound to its entities."""
    served = {_target(problem, i).key for i in current}
    predicate, ids = source
    for skill in problem.kb.skills_for(predicate):
        args = _bind_target(skill, ids)
        if args is None:
            continue
        intention = Intention(skill.name, args)
        if intention in current or target_of(skill, args).key in served:
            continue
        yield intention


def _bind_target(skill: Skill, ids: tuple[str, ...]) -> tuple[str, ...] | None:
    if len(skill.target.ids) != len(ids):
        return None
    env: dict[str, str] = {}
    for slot, name in zip(skill.target.ids, ids, strict=True):
        if slot.var is None:
            if slot.const != name:
                return None
        elif env.setdefault(slot.var, name) != name:
            return None
    if not all(p in env for p in skill.params):
        return None
    return tuple(env[p] for p in skill.params)


def _score(problem: Problem, run: Simulation) -> tuple[object, ...]:
    """Sort key, best first: reached, higher average (or score), fewer states, order."""
    supporting = run.intentions[1:]
    orders = tuple(_order(problem, i) for i in supporting)
    return (not run.satisfied, -run.score, run.steps, orders)


def _better(new: Simulation, old: Simulation) -> bool:
    if new.satisfied != old.satisfied:
        return new.satisfied
    return new.satisfied and new.score > old.score


@record
class MotionResult:
    """The motion planner's answer: a plan if the target was reached."""

    plan: MotionPlan | None
    simulation: Simulation


def plan_motion(
    problem: Problem,
    start: State,
    primary: Intention,
    achieved: frozenset[BeliefKey],
    sims: Simulations,
) -> MotionResult:
    """Add supporting intentions to `primary` to raise utility.

    First the paper's greedy repair. If its result still has negative utility
    and the repair depth is 2, every set of up to two supporting intentions
    that chaining from negative-utility sources can form is simulated, and
    the best of them, if it beats the greedy result, is repaired further.
    """
    target = _target(problem, primary)
    context = _Context(problem, start, target, achieved, sims)
    first = sims.run(start, (primary,), target, achieved)
    current, best = _greedy(context, (primary,), first)
    if _sources(best) and problem.settings.repair_depth >= 2:
        tried = _two_step(context, primary, first)
        wider = _winner(context, tried, best)
        _trace(sims, current, best, None, tried, wider)
        if wider is not None:
            current, best = _greedy(context, *wider)
    sims.forget()  # later calls start from other states or intentions
    plan = MotionPlan.of(best, start, achieved) if best.satisfied else None
    if sims.tracer.active:
        sims.tracer.emit(
            MotionPlanned(
                primary=primary.text(),
                intentions=tuple(i.text() for i in current),
                target=target.text(),
                steps=best.steps,
                utility=best.utility,
                reached_target=best.satisfied,
                negative_sources=_negative_json(best),
            )
        )
        trace_samples(sims.tracer, "motion_plan", _texts(current), best.samples)
    return MotionResult(plan, best)


@record
class _Context:
    """What every repair step of one motion-planning call shares."""

    problem: Problem
    start: State
    target: Target
    achieved: frozenset[BeliefKey]
    sims: Simulations


Tried = tuple[tuple[Intention, ...], Simulation]


def _extend(
    context: _Context, current: tuple[Intention, ...], source: BeliefKey
) -> list[Tried]:
    """`current` plus each candidate for `source`, simulated."""
    problem = context.problem
    tried: list[Tried] = []
    for candidate in candidates(problem, source, current):
        supporting = sorted((*current[1:], candidate), key=lambda i: _order(problem, i))
        intentions = (current[0], *supporting)
        run = context.sims.run(
            context.start, intentions, context.target, context.achieved
        )
        tried.append((intentions, run))
    return tried


def _winner(context: _Context, tried: list[Tried], best: Simulation) -> Tried | None:
    """The best of `tried` if it improves on `best`."""
    tried.sort(key=lambda pair: _score(context.problem, pair[1]))
    return tried[0] if tried and _better(tried[0][1], best) else None


def _greedy(
    context: _Context, current: tuple[Intention, ...], best: Simulation
) -> Tried:
    """Repair until no source improves or the set is full (paper 4.2)."""
    limit = context.problem.settings.max_supporting_intentions
    while len(current) - 1 < limit:
        repaired = _repair(context, current, best)
        if repaired is None:
            break
        current, best = repaired
    return current, best


def _repair(
    context: _Context, current: tuple[Intention, ...], best: Simulation
) -> Tried | None:
    """The first source (in step order) whose best candidate improves `best`."""
    for source in _sources(best):
        tried = _extend(context, current, source)
        winner = _winner(context, tried, best)
        _trace(context.sims, current, best, source, tried, winner)
        if winner is not None:
            return winner
    return None


def _two_step(context: _Context, primary: Intention, first: Simulation) -> list[Tried]:
    """Every set of one or two supporting intentions chained from sources."""
    found: dict[tuple[Intention, ...], Simulation] = {}
    limit = context.problem.settings.max_supporting_intentions
    for source in _sources(first):
        for intentions, run in _extend(context, (primary,), source):
            found.setdefault(intentions, run)
    if limit >= 2:
        for intentions, run in list(found.items()):
            for source in _sources(run):
                for extended, result in _extend(context, intentions, source):
                    found.setdefault(extended, result)
    if limit < 1:
        return []
    return list(found.items())


def _sources(run: Simulation) -> list[BeliefKey]:
    """Distinct negative-utility beliefs, earliest first.

    With sampled futures, those of the samples too (at the earliest step
    any sample has them), after the run's own at the same step.
    """
    found = [(e.step, 0, e.key) for e in run.negative]
    if run.samples is not None:
        found.extend((step, 1, key) for key, step in run.samples.sources)
    seen: list[BeliefKey] = []
    for _, _, key in sorted(found):
        if key not in seen:
            seen.append(key)
    return seen


def _negative_json(run: Simulation) -> tuple[dict[str, Any], ...]:
    return source_summary(e.to_json() for e in run.negative)


def _trace(
    sims: Simulations,
    base: tuple[Intention, ...],
    base_run: Simulation,
    source: BeliefKey | None,
    tried: list[tuple[tuple[Intention, ...], Simulation]],
    winner: tuple[tuple[Intention, ...], Simulation] | None,
) -> None:
    """One `MotionCandidate` per set in `tried`, against `base` and its run."""
    if not sims.tracer.active:
        return
    text = key_text(source) if source else "(two-step search)"
    repaired = [s for s in _negative_json(base_run) if s["belief"] == text]
    first = min((s["first_step"] for s in repaired), default=None)
    lost = sum(s["utility"] for s in repaired) if repaired else None
    if tried:
        trace_samples(sims.tracer, "base", _texts(base), base_run.samples)
    for intentions, run in tried:
        sims.tracer.emit(
            MotionCandidate(
                primary=base[0].text(),
                intentions=tuple(i.text() for i in intentions),
                base=tuple(i.text() for i in base),
                added=tuple(i.text() for i in intentions if i not in base),
                source=text,
                source_step=first,
                source_utility=lost,
                base_steps=base_run.steps,
                base_utility=base_run.utility,
                base_average_utility=base_run.average_utility,
                base_reached_target=base_run.satisfied,
                steps=run.steps,
                utility=run.utility,
                average_utility=run.average_utility,
                ending=run.ending.value,
                reached_target=run.satisfied,
                negative_sources=_negative_json(run),
                chosen=winner is not None and winner[0] == intentions,
            )
        )
        trace_samples(sims.tracer, "motion_candidate", _texts(intentions), run.samples)


def _texts(intentions: tuple[Intention, ...]) -> tuple[str, ...]:
    return tuple(i.text() for i in intentions)
