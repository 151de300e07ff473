"""Motion searches rebuilt from a trace: why each supporting intention is there.

The motion planner emits its ``motion_candidate`` events and then one
``motion_plan`` event per call, and calls never nest, so the candidates
since the previous ``motion_plan`` belong to the next one. Consecutive
candidates with the same base set and source are one *repair attempt*: the
sets tried for one negative-utility source, with the one chosen (if any
improved). Walking the chosen attempts in order tells which attempt added
each supporting intention of the result; a set the two-step search chose
replaces the whole supporting set, so its intentions are all credited to it.

Entry point: `motion_searches`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from pugu.trace.events import Event, MotionCandidate, MotionPlanned, MotionSampled

TWO_STEP = "(two-step search)"
"""The source named by candidates of the two-step search."""


@dataclass(frozen=True, slots=True, kw_only=True)
class Source:
    """Negative utility of one belief under one motive in one run."""

    belief: str
    motive: str
    first_step: int
    utility: float
    states: int


@dataclass(frozen=True, slots=True, kw_only=True)
class Sampled:
    """What a run's sampled futures said (``plan-samples``; `MotionSampled`)."""

    samples: int
    mean: float
    spread: float
    score: float
    negative: tuple[tuple[str, int], ...]  # belief, futures it cost utility in

    def futures(self, belief: str) -> int:
        """In how many futures `belief` cost utility."""
        return next((n for b, n in self.negative if b == belief), 0)

    @staticmethod
    def of(event: MotionSampled) -> Sampled:
        """The figures of a ``samples`` event."""
        return Sampled(
            samples=event.samples,
            mean=event.expected_average_utility,
            spread=event.average_utility_sd,
            score=event.score,
            negative=tuple((n["belief"], n["samples"]) for n in event.negative),
        )


@dataclass(frozen=True, slots=True, kw_only=True)
class Alternative:
    """One intention set tried in a repair attempt, with its score."""

    intentions: tuple[str, ...]
    added: tuple[str, ...]
    steps: int
    utility: float
    average_utility: float
    reached_target: bool
    ending: str
    chosen: bool
    remaining: tuple[Source, ...]  # negative utility its run still has
    sampled: Sampled | None = None


@dataclass(frozen=True, slots=True, kw_only=True)
class Repair:
    """The sets tried for one source of the base run, best first as scored."""

    number: int  # 1-based, in the order of the search
    two_step: bool
    source: str
    source_step: int | None
    source_utility: float | None
    base: tuple[str, ...]
    base_steps: int
    base_utility: float
    base_average_utility: float
    base_reached_target: bool
    alternatives: tuple[Alternative, ...]
    base_sampled: Sampled | None = None

    @property
    def chosen(self) -> Alternative | None:
        """The alternative that improved on the base run, if one did."""
        return next((a for a in self.alternatives if a.chosen), None)


@dataclass(frozen=True, slots=True, kw_only=True)
class Addition:
    """Why one supporting intention is in a motion plan: the attempt that added it."""

    intention: str
    repair: int | None  # its `Repair` number; None if the trace lacks it


@dataclass(frozen=True, slots=True, kw_only=True)
class MotionSearch:
    """One call of the motion planner: its result and every repair attempt."""

    number: int  # 1-based, in trace order
    primary: str
    intentions: tuple[str, ...]
    target: str
    steps: int
    utility: float
    reached_target: bool
    remaining: tuple[Source, ...]
    repairs: tuple[Repair, ...]
    additions: tuple[Addition, ...]
    sampled: Sampled | None = None

    @property
    def average_utility(self) -> float:
        """Utility per simulated state."""
        return self.utility / self.steps

    def credited(self, repair: Repair) -> tuple[str, ...]:
        """The supporting intentions of the result that `repair` added."""
        return tuple(a.intention for a in self.additions if a.repair == repair.number)


def sources(items: Iterable[Mapping[str, Any]]) -> tuple[Source, ...]:
    """`Source` records from the JSON summaries a trace holds."""
    return tuple(Source(**dict(item)) for item in items)


def motion_searches(events: Iterable[Event]) -> tuple[MotionSearch, ...]:
    """Every motion-planner call in the trace, in order."""
    found: list[MotionSearch] = []
    pending: list[MotionCandidate] = []
    sampled: dict[int, Sampled] = {}  # by id of the candidate (or plan) event
    bases: dict[int, Sampled] = {}  # by id of the candidate after a base's
    base: Sampled | None = None
    last: Event | None = None
    for event in events:
        if isinstance(event, MotionCandidate):
            pending.append(event)
            if base is not None:
                bases[id(event)], base = base, None
        elif isinstance(event, MotionPlanned):
            found.append(_search(len(found) + 1, event, pending, sampled, bases))
            pending, sampled, bases = [], {}, {}  # ids of live events only
        elif isinstance(event, MotionSampled):
            if event.of == "base":
                base = Sampled.of(event)
            elif event.of == "motion_plan" and isinstance(last, MotionPlanned):
                found[-1] = replace(found[-1], sampled=Sampled.of(event))
            elif isinstance(last, MotionCandidate):
                sampled[id(last)] = Sampled.of(event)
        last = event
    return tuple(found)


def _search(
    number: int,
    result: MotionPlanned,
    candidates: list[MotionCandidate],
    sampled: Mapping[int, Sampled],
    bases: Mapping[int, Sampled],
) -> MotionSearch:
    repairs = _repairs(candidates, sampled, bases)
    credited: dict[str, int] = {}
    for repair in repairs:
        chosen = repair.chosen
        if chosen is None:
            continue
        if repair.two_step:
            credited = {i: repair.number for i in chosen.intentions[1:]}
        else:
            credited.update({i: repair.number for i in chosen.added})
    return MotionSearch(
        number=number,
        primary=result.primary,
        intentions=result.intentions,
        target=result.target,
        steps=result.steps,
        utility=result.utility,
        reached_target=result.reached_target,
        remaining=sources(result.negative_sources),
        repairs=tuple(repairs),
        additions=tuple(
            Addition(intention=i, repair=credited.get(i)) for i in result.intentions[1:]
        ),
    )


def _repairs(
    candidates: list[MotionCandidate],
    sampled: Mapping[int, Sampled],
    bases: Mapping[int, Sampled],
) -> list[Repair]:
    groups: list[list[MotionCandidate]] = []
    for candidate in candidates:
        last = groups[-1][0] if groups else None
        if last is not None and (last.base, last.source) == (
            candidate.base,
            candidate.source,
        ):
            groups[-1].append(candidate)
        else:
            groups.append([candidate])
    return [
        _repair(number, group, sampled, bases) for number, group in enumerate(groups, 1)
    ]


def _repair(
    number: int,
    group: list[MotionCandidate],
    sampled: Mapping[int, Sampled],
    bases: Mapping[int, Sampled],
) -> Repair:
    first = group[0]
    return Repair(
        number=number,
        two_step=first.source == TWO_STEP,
        source=first.source,
        source_step=first.source_step,
        source_utility=first.source_utility,
        base=first.base,
        base_steps=first.base_steps,
        base_utility=first.base_utility,
        base_average_utility=first.base_average_utility,
        base_reached_target=first.base_reached_target,
        alternatives=tuple(
            Alternative(
                intentions=c.intentions,
                added=c.added,
                steps=c.steps,
                utility=c.utility,
                average_utility=c.average_utility,
                reached_target=c.reached_target,
                ending=c.ending,
                chosen=c.chosen,
                remaining=sources(c.negative_sources),
                sampled=sampled.get(id(c)),
            )
            for c in group
        ),
        base_sampled=bases.get(id(first)),
    )
