"""Typed trace events: what the engines report about their mental structures.

Every engine takes a tracer and emits these records; none of them prints.
Each event has a ``kind`` (the ``event`` field of its JSON line), a ``level``
(which ``--trace-level`` keeps it: ``plan``, ``sim`` or ``all``) and fields
that are already plain JSON values, so writing a trace never needs to know
engine types. Measured times appear only in fields named ``seconds``.
`EVENTS` maps each kind to its class, and `event_from_json` reads a JSON
object back into its event (the trace schema, ``schema.json``, describes
every field).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import asdict, fields
from enum import StrEnum
from typing import Any, ClassVar

from pugu.records import record


class TraceLevel(StrEnum):
    """How much of a run a trace keeps, from least to most."""

    PLAN = "plan"  # planner decisions: task nodes, motion candidates, ranking
    SIM = "sim"  # plus one summary per simulation
    ALL = "all"  # plus every simulated state

    @property
    def rank(self) -> int:
        """0 for plan, 1 for sim, 2 for all."""
        return list(TraceLevel).index(self)


@record(kw_only=True)
class Event:
    """Base of every trace event."""

    kind: ClassVar[str] = "event"
    level: ClassVar[TraceLevel] = TraceLevel.PLAN

    def to_json(self) -> dict[str, Any]:
        """The event as a JSON object with its kind under ``event``."""
        return {"event": self.kind, **asdict(self)}


@record(kw_only=True)
class RunStarted(Event):
    """First event of a run: what ran, on which inputs, with which settings."""

    kind: ClassVar[str] = "run_started"
    command: str
    schema_version: int
    pugu_version: str
    trace_level: str
    inputs: tuple[dict[str, str], ...]
    settings: dict[str, Any]


@record(kw_only=True)
class RunFinished(Event):
    """Last event of a run: its status and statistics."""

    kind: ClassVar[str] = "run_finished"
    status: str
    stats: dict[str, Any]


@record(kw_only=True)
class StateSimulated(Event):
    """One simulated cycle: beliefs, active intentions, controls, effects, utility."""

    kind: ClassVar[str] = "state"
    level: ClassVar[TraceLevel] = TraceLevel.ALL
    simulation: int
    step: int
    beliefs: tuple[dict[str, Any], ...]
    active: tuple[dict[str, Any], ...]
    controls: tuple[dict[str, Any], ...]
    changes: tuple[dict[str, Any], ...]
    utilities: tuple[dict[str, Any], ...]


@record(kw_only=True)
class SimulationFinished(Event):
    """A mental simulation ended."""

    kind: ClassVar[str] = "simulation"
    level: ClassVar[TraceLevel] = TraceLevel.SIM
    simulation: int
    intentions: tuple[str, ...]
    target: str
    steps: int
    ending: str
    utility: float
    average_utility: float
    negative_utility: tuple[dict[str, Any], ...]


@record(kw_only=True)
class MotionCandidate(Event):
    """A motion-plan candidate scored against the set it would repair.

    `base` is the intention set being repaired and `added` the intentions
    this candidate has that `base` lacks. `source` is the negative-utility
    belief the candidate was retrieved for (``(two-step search)`` for the
    sets of the two-step search, whose base is the greedy result), with the
    first step (`source_step`) and total (`source_utility`) of its negative
    utility in the base run. `negative_sources` summarises what negative
    utility the candidate's own run still has (see `source_summary`).
    """

    kind: ClassVar[str] = "motion_candidate"
    primary: str
    intentions: tuple[str, ...]
    base: tuple[str, ...]
    added: tuple[str, ...]
    source: str
    source_step: int | None
    source_utility: float | None
    base_steps: int
    base_utility: float
    base_average_utility: float
    base_reached_target: bool
    steps: int
    utility: float
    average_utility: float
    ending: str
    reached_target: bool
    negative_sources: tuple[dict[str, Any], ...]
    chosen: bool


@record(kw_only=True)
class MotionPlanned(Event):
    """The motion planner's result for one primary intention."""

    kind: ClassVar[str] = "motion_plan"
    primary: str
    intentions: tuple[str, ...]
    target: str
    steps: int
    utility: float
    reached_target: bool
    negative_sources: tuple[dict[str, Any], ...]


@record(kw_only=True)
class MotionSampled(Event):
    """What the sampled futures of a motion candidate or plan say (plan-samples).

    It follows the ``motion_candidate`` or ``motion_plan`` event of the same
    `intentions` (`of` says which), or, `of` ``base``, comes before the
    candidates of a repair attempt, for the set they extend. `samples`
    futures were simulated; their average utilities have the mean
    `expected_average_utility` and the standard deviation
    `average_utility_sd`; `score` is what the planner
    compared (the mean minus ``plan-risk`` deviations); `satisfied` futures
    reached the target; `negative` counts, per belief, the futures in which
    it cost utility. Traces of unsampled planning have no such event.
    """

    kind: ClassVar[str] = "samples"
    of: str  # base, motion_candidate or motion_plan
    intentions: tuple[str, ...]
    samples: int
    expected_average_utility: float
    average_utility_sd: float
    score: float
    satisfied: int
    negative: tuple[dict[str, Any], ...]


@record(kw_only=True)
class TaskNode(Event):
    """A task-planner node: a (sub)problem expanded, failed or solved.

    `unsatisfied` are the node's goals that do not hold in its state. For a
    ``candidate`` event, `intention` was retrieved for `goal` (its target),
    and `unmet` are those of its belief `conditions` that do not hold: the
    goals of the down subproblem that follows. A ``forward`` event marks the
    node where forward-chaining search starts or goes one motion plan
    deeper, with its `reason`; its steps are nodes of role ``forward``. A
    ``pass`` event opens each pass of utility-guided search at its top node,
    the pass's budget in `reason` (schema version 2).
    """

    kind: ClassVar[str] = "task_node"
    node: int
    parent: int | None
    role: str  # top, down, right or forward
    status: str  # expanded, candidate, failed, solved, forward or pass
    goals: tuple[str, ...]
    unsatisfied: tuple[str, ...]
    intention: str | None
    goal: str | None
    conditions: tuple[str, ...]
    unmet: tuple[str, ...]
    reason: str | None


@record(kw_only=True)
class PlansRanked(Event):
    """The final ranking of task plans, with what each plan's utility is made of.

    Each plan also says which top-level goals hold at its end
    (``goals_held``, ``goals_unmet``), which were achieved and then undone
    (``goals_undone``) and how many of its states had negative utility
    (``negative_states``); traces of schema version 1 lack these four.
    """

    kind: ClassVar[str] = "ranking"
    plans: tuple[dict[str, Any], ...]


@record(kw_only=True)
class CycleExecuted(Event):
    """One executed cycle in a world: percepts, beliefs, controls, prediction."""

    kind: ClassVar[str] = "executed"
    level: ClassVar[TraceLevel] = TraceLevel.ALL
    cycle: int
    motion: int
    step: int
    percepts: tuple[dict[str, Any], ...]
    beliefs: tuple[dict[str, Any], ...]
    controls: tuple[dict[str, Any], ...]
    predicted: tuple[dict[str, Any], ...]


@record(kw_only=True)
class DivergenceFound(Event):
    """Monitoring found the world diverging from the prediction."""

    kind: ClassVar[str] = "divergence"
    cycle: int
    amount: float | None
    reason: str
    entity: str


@record(kw_only=True)
class Replanned(Event):
    """A new plan from the perceived state."""

    kind: ClassVar[str] = "replan"
    cycle: int
    replans: int
    motion_plans: tuple[str, ...]


EVENTS: dict[str, type[Event]] = {
    cls.kind: cls
    for cls in (
        RunStarted,
        RunFinished,
        StateSimulated,
        SimulationFinished,
        MotionCandidate,
        MotionSampled,
        MotionPlanned,
        TaskNode,
        PlansRanked,
        CycleExecuted,
        DivergenceFound,
        Replanned,
    )
}
"""Every event class by its kind."""


def event_from_json(data: Mapping[str, Any]) -> Event:
    """The event a JSON object (one trace line) describes.

    The object must already be valid against the trace schema; lists of the
    event's tuple fields become tuples again.
    """
    cls = EVENTS[data["event"]]
    values = {
        f.name: tuple(data[f.name]) if isinstance(data[f.name], list) else data[f.name]
        for f in fields(cls)
    }
    return cls(**values)


def source_summary(
    utilities: Iterable[Mapping[str, Any]],
) -> tuple[dict[str, Any], ...]:
    """Negative utility events grouped by belief and motive, earliest first.

    Each entry is ``{belief, motive, first_step, utility, states}``: where
    a source of negative utility first appears, its total and how many
    states it cost. `utilities` are utility events as JSON (``step``,
    ``motive``, ``belief``, ``value``).
    """
    groups: dict[tuple[str, str], dict[str, Any]] = {}
    for event in utilities:
        if event["value"] >= 0:
            continue
        key = (event["belief"], event["motive"])
        group = groups.get(key)
        if group is None:
            groups[key] = {
                "belief": event["belief"],
                "motive": event["motive"],
                "first_step": event["step"],
                "utility": event["value"],
                "states": 1,
            }
        else:
            group["first_step"] = min(group["first_step"], event["step"])
            group["utility"] += event["value"]
            group["states"] += 1
    ordered = sorted(groups.values(), key=lambda g: (g["first_step"], g["belief"]))
    return tuple(ordered)
