"""Typed trace events: what the engines report about their mental structures.

Every engine takes a tracer and emits these records; none of them prints.
Each event has a ``kind`` (the ``event`` field of its JSON line) and fields
that are already plain JSON values, so writing a trace never needs to know
engine types. Measured times appear only in fields named ``seconds``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any, ClassVar


@dataclass(frozen=True, slots=True, kw_only=True)
class Event:
    """Base of every trace event."""

    kind: ClassVar[str] = "event"

    def to_json(self) -> dict[str, Any]:
        """The event as a JSON object with its kind under ``event``."""
        return {"event": self.kind, **asdict(self)}


@dataclass(frozen=True, slots=True, kw_only=True)
class RunStarted(Event):
    """First event of a run: what ran, on which inputs, with which settings."""

    kind: ClassVar[str] = "run_started"
    command: str
    pugu_version: str
    inputs: tuple[dict[str, str], ...]
    settings: dict[str, Any]


@dataclass(frozen=True, slots=True, kw_only=True)
class RunFinished(Event):
    """Last event of a run: its status and statistics."""

    kind: ClassVar[str] = "run_finished"
    status: str
    stats: dict[str, Any]


@dataclass(frozen=True, slots=True, kw_only=True)
class StateSimulated(Event):
    """One simulated cycle: beliefs, active intentions, controls, effects, utility."""

    kind: ClassVar[str] = "state"
    simulation: int
    step: int
    beliefs: tuple[dict[str, Any], ...]
    active: tuple[dict[str, Any], ...]
    controls: tuple[dict[str, Any], ...]
    changes: tuple[dict[str, Any], ...]
    utilities: tuple[dict[str, Any], ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class SimulationFinished(Event):
    """A mental simulation ended."""

    kind: ClassVar[str] = "simulation"
    simulation: int
    intentions: tuple[str, ...]
    target: str
    steps: int
    ending: str
    utility: float
    average_utility: float
    negative_utility: tuple[dict[str, Any], ...]


@dataclass(frozen=True, slots=True, kw_only=True)
class MotionCandidate(Event):
    """A motion-plan candidate scored against the current best."""

    kind: ClassVar[str] = "motion_candidate"
    primary: str
    intentions: tuple[str, ...]
    source: str
    steps: int
    utility: float
    average_utility: float
    reached_target: bool
    chosen: bool


@dataclass(frozen=True, slots=True, kw_only=True)
class MotionPlanned(Event):
    """The motion planner's result for one primary intention."""

    kind: ClassVar[str] = "motion_plan"
    primary: str
    intentions: tuple[str, ...]
    target: str
    steps: int
    utility: float
    reached_target: bool


@dataclass(frozen=True, slots=True, kw_only=True)
class TaskNode(Event):
    """A task-planner node: a (sub)problem expanded, failed or solved."""

    kind: ClassVar[str] = "task_node"
    node: int
    parent: int | None
    role: str  # top, down or right
    status: str  # expanded, failed, solved
    goals: tuple[str, ...]
    intention: str | None
    reason: str | None


@dataclass(frozen=True, slots=True, kw_only=True)
class PlansRanked(Event):
    """The final ranking of task plans."""

    kind: ClassVar[str] = "ranking"
    plans: tuple[dict[str, Any], ...]
