"""The answers ``pugu explain`` gives, put together from a trace alone.

`explain` answers every question at once: why the top plan beat the others
(`Comparison`, from the ranking: average utility, then fewer states, then
skill order; with what each plan's utility is made of), why each supporting
intention of its motion plans was added (`pugu.explain.motions`), why each
subproblem exists and why each skill was chosen for a goal
(`pugu.explain.tasks`), and, when there is no plan, why not (`Failure`,
`pugu.explain.failures`).
For a search in passes (iterative deepening over the motion-plan budget),
the passes are named and the nodes and failures are those of the last pass.
`about` narrows an explanation to the parts that mention one structure
(an intention or a belief), for ``--why``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from pugu.explain.failures import Failure, failures_of
from pugu.explain.motions import MotionSearch, Source, motion_searches, sources
from pugu.explain.reading import Trace
from pugu.explain.tasks import Node, Pass, last_pass, search_passes, task_nodes
from pugu.trace.events import PlansRanked, SimulationFinished, source_summary


@dataclass(frozen=True, slots=True, kw_only=True)
class RankedMotion:
    """A motion plan of a ranked task plan, and the search that built it."""

    intentions: tuple[str, ...]
    target: str
    steps: int
    utility: float
    achieved: tuple[str, ...]  # top-level goals it achieved
    motives: tuple[str, ...]  # achievement motives that can reward them
    negative: tuple[Source, ...]
    search: int | None  # the `MotionSearch` number, when the trace has it


@dataclass(frozen=True, slots=True, kw_only=True)
class RankedPlan:
    """A task plan as ranked, with the parts of its utility.

    `goals_held` and `goals_unmet` split the top-level goals by whether they
    hold at the plan's end, `goals_undone` are goals a motion plan achieved
    that no longer hold there, and `negative_states` counts its states with
    negative utility; all four are None for a trace of schema version 1,
    which does not record them.
    """

    rank: int
    complete: bool
    average_utility: float
    utility: float
    steps: int
    motions: tuple[RankedMotion, ...]
    goals_held: tuple[str, ...] | None = None
    goals_unmet: tuple[str, ...] | None = None
    goals_undone: tuple[str, ...] | None = None
    negative_states: int | None = None
    score: float | None = None
    """With ``plan-samples``: the sampled score the ranking compared."""

    @property
    def achieved(self) -> tuple[str, ...]:
        """Top-level goals its motion plans achieved that hold at its end.

        A goal achieved and then undone is not among them (a version-1
        trace cannot tell: there every goal a motion plan achieved counts).
        """
        undone = set(self.goals_undone or ())
        found = (g for m in self.motions for g in m.achieved if g not in undone)
        return tuple(dict.fromkeys(found))

    @property
    def negative_utility(self) -> float:
        """The sum of every negative utility its motion plans met."""
        return sum(s.utility for m in self.motions for s in m.negative)

    @property
    def positive_utility(self) -> float:
        """Utility not explained by negative events: achievements and rewards."""
        return self.utility - self.negative_utility


@dataclass(frozen=True, slots=True, kw_only=True)
class Comparison:
    """Why the top plan ranks above another plan: the first criterion that differs."""

    winner: int
    loser: int
    criterion: str  # sampled score, average utility, states, skill order
    winner_value: float | None
    loser_value: float | None
    sampled: bool = False  # the plans were compared by their sampled scores


@dataclass(frozen=True, slots=True, kw_only=True)
class SimulationRun:
    """One mental simulation a trace summarises (shown for ``pugu simulate``)."""

    intentions: tuple[str, ...]
    target: str
    steps: int
    ending: str
    utility: float
    average_utility: float
    negative: tuple[Source, ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class Explanation:
    """Everything a trace says about why its run ended as it did."""

    trace: str
    command: str
    status: str | None  # None for an incomplete trace
    complete: bool
    cut: bool
    trace_level: str
    trace_pugu_version: str
    inputs: tuple[dict[str, str], ...]
    settings: dict[str, Any]
    stats: dict[str, Any]
    plans: tuple[RankedPlan, ...]
    comparisons: tuple[Comparison, ...]
    searches: tuple[MotionSearch, ...]
    nodes: tuple[Node, ...]
    failures: tuple[Failure, ...]
    simulations: tuple[SimulationRun, ...]  # only for runs that are not planning
    subject: str | None = None  # the structure ``--why`` asked about
    passes: tuple[Pass, ...] = ()  # of utility-guided search; `nodes`: the last's


def explain(trace: Trace) -> Explanation:
    """Every answer the trace supports."""
    searches = motion_searches(trace.events)
    passes = search_passes(trace.events)
    nodes = last_pass(task_nodes(trace.events), passes)
    ranking = trace.of(PlansRanked)
    plans = _plans(ranking[-1], searches, passes) if ranking else ()
    finished = trace.finished
    status = finished.status if finished else None
    stats = dict(finished.stats) if finished else {}
    complete = any(p.complete for p in plans)
    return Explanation(
        trace=trace.path,
        command=trace.started.command,
        status=status,
        complete=trace.complete,
        cut=trace.cut,
        trace_level=trace.started.trace_level,
        trace_pugu_version=trace.started.pugu_version,
        inputs=trace.started.inputs,
        settings=trace.started.settings,
        stats=stats,
        plans=plans,
        comparisons=tuple(_compare(plans[0], p) for p in plans[1:]),
        searches=searches,
        nodes=nodes,
        failures=failures_of(status, stats, complete, nodes, searches, passes, trace),
        simulations=() if trace.started.command == "plan" else _simulations(trace),
        passes=passes,
    )


def _simulations(trace: Trace) -> tuple[SimulationRun, ...]:
    return tuple(
        SimulationRun(
            intentions=s.intentions,
            target=s.target,
            steps=s.steps,
            ending=s.ending,
            utility=s.utility,
            average_utility=s.average_utility,
            negative=sources(source_summary(s.negative_utility)),
        )
        for s in trace.of(SimulationFinished)
    )


def _plans(
    ranking: PlansRanked, searches: tuple[MotionSearch, ...], passes: tuple[Pass, ...]
) -> tuple[RankedPlan, ...]:
    return tuple(
        RankedPlan(
            rank=plan["rank"],
            complete=plan["complete"],
            average_utility=plan["average_utility"],
            utility=plan["utility"],
            steps=plan["steps"],
            motions=_motions(plan, searches, passes),
            goals_held=_texts(plan.get("goals_held")),
            goals_unmet=_texts(plan.get("goals_unmet")),
            goals_undone=_texts(plan.get("goals_undone")),
            negative_states=plan.get("negative_states"),
            score=plan["samples"]["score"] if "samples" in plan else None,
        )
        for plan in ranking.plans
    )


def _texts(value: list[str] | None) -> tuple[str, ...] | None:
    """A list of a version-2 ranking as a tuple; None where version 1 lacks it."""
    return None if value is None else tuple(value)


def _motions(
    plan: dict[str, Any], searches: tuple[MotionSearch, ...], passes: tuple[Pass, ...]
) -> tuple[RankedMotion, ...]:
    """The plan's motion plans, each matched to the search that built it.

    A plan's motion plans were built in execution order, so they are matched
    to the searches in order, each to the first later search with the same
    intentions, target, steps and utility. Utility-guided search plans its
    motion plans anew in each pass, so they are matched within the latest
    pass that made them all, when one did (the last pass, whose nodes are
    shown, for a plan it found), else over the whole trace.
    """
    details = list(zip(plan["motion_plans"], plan["motion_details"], strict=True))
    keys: list[tuple[object, ...]] = [
        (tuple(intentions), detail["target"], detail["steps"], detail["utility"])
        for intentions, detail in details
    ]
    numbers = _in_a_pass(keys, searches, passes) or _in_order(keys, searches)
    motions: list[RankedMotion] = []
    for (intentions, detail), found in zip(details, numbers, strict=True):
        motions.append(
            RankedMotion(
                intentions=tuple(intentions),
                target=detail["target"],
                steps=detail["steps"],
                utility=detail["utility"],
                achieved=tuple(a["goal"] for a in detail["achieved"]),
                motives=tuple(
                    sorted({m for a in detail["achieved"] for m in a["motives"]})
                ),
                negative=sources(detail["negative_sources"]),
                search=found,
            )
        )
    return tuple(motions)


def _in_a_pass(
    keys: list[tuple[object, ...]],
    searches: tuple[MotionSearch, ...],
    passes: tuple[Pass, ...],
) -> list[int | None] | None:
    """The searches of the latest pass that match every key in order, if any."""
    if not passes:
        return None
    starts = [p.first_search for p in passes]
    ends = [*starts[1:], len(searches) + 1]
    for start, end in reversed(list(zip(starts, ends, strict=True))):
        numbers = _in_order(keys, searches[start - 1 : end - 1])
        if keys and all(n is not None for n in numbers):
            return numbers
    return None


def _in_order(
    keys: list[tuple[object, ...]], searches: tuple[MotionSearch, ...]
) -> list[int | None]:
    """For each key, the first later search with it, else the first with it."""
    numbers: list[int | None] = []
    after = 0
    for key in keys:
        later = (i for i, s in enumerate(searches) if i >= after and _key(s) == key)
        anywhere = (i for i, s in enumerate(searches) if _key(s) == key)
        index = next(later, next(anywhere, None))
        after = index + 1 if index is not None else after
        numbers.append(searches[index].number if index is not None else None)
    return numbers


def _key(search: MotionSearch) -> tuple[object, ...]:
    return (search.intentions, search.target, search.steps, search.utility)


def _compare(winner: RankedPlan, loser: RankedPlan) -> Comparison:
    """The first ranking criterion on which `winner` beats `loser`."""
    if winner.score is not None and loser.score is not None:
        if winner.score != loser.score:
            return Comparison(
                winner=winner.rank,
                loser=loser.rank,
                criterion="sampled score",
                winner_value=winner.score,
                loser_value=loser.score,
            )
    elif winner.average_utility != loser.average_utility:
        return Comparison(
            winner=winner.rank,
            loser=loser.rank,
            criterion="average utility",
            winner_value=winner.average_utility,
            loser_value=loser.average_utility,
        )
    sampled = winner.score is not None and loser.score is not None
    if winner.steps != loser.steps:
        return Comparison(
            winner=winner.rank,
            loser=loser.rank,
            criterion="states",
            winner_value=winner.steps,
            loser_value=loser.steps,
            sampled=sampled,
        )
    return Comparison(
        winner=winner.rank,
        loser=loser.rank,
        criterion="skill order",
        winner_value=None,
        loser_value=None,
        sampled=sampled,
    )
