"""Settings: thresholds, limits and planner parameters, with the paper's defaults.

A `Settings` value travels to every engine; nothing reads a global. Problem
files set values with ``:settings ((NAME VALUE) ...)`` and the command line
with ``--set NAME=VALUE``; both go through `apply_settings`, which also
accepts the knowledge file's named parameters (such as ``avoid-gain``).
Every setting has a documented default in `SETTINGS`.

Three settings bound how files are read (`READING_SETTINGS`:
``max-file-bytes``, ``max-depth`` and ``any-knowledge-file``). A file cannot
loosen the limits it is read under, so they are taken from the command line
only; in a file's ``:settings`` they are an error. docs/reliability.md lists
every limit.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import field, replace
from types import MappingProxyType

from pugu.errors import PugScenarioError
from pugu.lang.nearby import suggest
from pugu.lang.reader import BadNumber, ReaderLimits, number_value
from pugu.lang.span import Span
from pugu.lang.syntax import Value
from pugu.records import record


@record(kw_only=True)
class Settings:
    """Every tunable number of the architecture, frozen."""

    inference_threshold: float = 0.0
    satisfaction_threshold: float = 0.99
    step_limit: int = 500
    max_motion_plans: int = 8
    max_solutions: int = 3
    positive_solutions: int = 1
    utility_guided: int = 1
    forward_search_depth: int = 100
    max_supporting_intentions: int = 6
    repair_depth: int = 2
    node_limit: int = 10_000
    cpu_limit: float = 120.0
    max_beliefs: int = 1_000_000
    memory_limit: int = 2048
    kept_trajectories: int = 4
    max_entities: int = 200_000
    max_file_bytes: int = 10_000_000
    max_depth: int = 200
    any_knowledge_file: int = 0
    plan_samples: int = 0
    plan_seed: int = 0
    plan_risk: float = 0.0
    plan_act_noise: float = 0.0
    plan_dist_noise: float = 0.0
    plan_angle_noise: float = 0.0
    parameters: Mapping[str, Value] = field(
        default_factory=lambda: MappingProxyType({})
    )

    def parameter(self, name: str) -> Value:
        """The value of the knowledge file's parameter `name`."""
        return self.parameters[name]

    def reader_limits(self) -> ReaderLimits:
        """The limits files are read under (``max-file-bytes``, ``max-depth``)."""
        return ReaderLimits(
            max_bytes=self.max_file_bytes,
            max_depth=self.max_depth,
            any_knowledge=bool(self.any_knowledge_file),
        )


@record
class SettingSpec:
    """One setting: its attribute, its type, and what it means."""

    attribute: str
    kind: type
    low: float
    high: float
    doc: str


SETTINGS: dict[str, SettingSpec] = {
    "inference-threshold": SettingSpec(
        "inference_threshold",
        float,
        0.0,
        1.0,
        "beliefs are kept only when their veracity exceeds this (default 0)",
    ),
    "satisfaction-threshold": SettingSpec(
        "satisfaction_threshold",
        float,
        0.0,
        1.0,
        "a belief is satisfied at or above this veracity (default 0.99)",
    ),
    "step-limit": SettingSpec(
        "step_limit", int, 1, 1e9, "most states in one mental simulation (500)"
    ),
    "max-motion-plans": SettingSpec(
        "max_motion_plans",
        int,
        1,
        1e6,
        "most motion plans in one task-plan candidate (paper: 8)",
    ),
    "max-solutions": SettingSpec(
        "max_solutions", int, 1, 1e6, "task plans to find before stopping (paper: 3)"
    ),
    "positive-solutions": SettingSpec(
        "positive_solutions",
        int,
        0,
        1,
        "1: only plans with positive utility count toward max-solutions, as "
        "the paper says (the best is still returned when none is positive); "
        "0: every complete plan counts (1)",
    ),
    "utility-guided": SettingSpec(
        "utility_guided",
        int,
        0,
        2,
        "0: the paper's depth-first search, trying intentions in goal order; "
        "1: depth first, trying first at each choice the intentions whose "
        "motion plan leaves the fewest goals unmet and scores the best "
        "average utility; 2: as 1, in passes that deepen the motion-plan "
        "budget one plan at a time (fewest motion plans first, with forward "
        "chaining beside means-ends unless the first pass finds a complete "
        "plan) (1)",
    ),
    "forward-search-depth": SettingSpec(
        "forward_search_depth",
        int,
        0,
        1e6,
        "most motion plans of the forward-chaining search the task planner "
        "falls back on when means-ends analysis finds no complete plan for a "
        "problem, or its first plan undoes a goal it achieved (also bounded "
        "by max-motion-plans); 0: no fallback (100)",
    ),
    "max-supporting-intentions": SettingSpec(
        "max_supporting_intentions",
        int,
        0,
        1e6,
        "most intentions the motion planner adds to a primary one (6)",
    ),
    "repair-depth": SettingSpec(
        "repair_depth",
        int,
        1,
        2,
        "1: the paper's greedy repair only; 2: when greedy repair leaves "
        "negative utility, also search all sets of up to two supporting "
        "intentions (2)",
    ),
    "node-limit": SettingSpec(
        "node_limit", int, 1, 1e12, "most task-planner nodes expanded (10000)"
    ),
    "cpu-limit": SettingSpec(
        "cpu_limit", float, 0.0, 1e9, "most CPU seconds for one planning call (120)"
    ),
    "max-beliefs": SettingSpec(
        "max_beliefs", int, 1, 1e12, "most beliefs in one state (1000000)"
    ),
    "memory-limit": SettingSpec(
        "memory_limit",
        int,
        16,
        1e7,
        "most megabytes of memory the process may use while it simulates, "
        "checked every 1024 simulated steps (2048)",
    ),
    "kept-trajectories": SettingSpec(
        "kept_trajectories",
        int,
        0,
        1e6,
        "most simulated runs whose every state one motion-planning call keeps "
        "to share steps between candidates; 0 keeps none (4)",
    ),
    "max-entities": SettingSpec(
        "max_entities",
        int,
        1,
        1e7,
        "most percepts (entities) in one scenario (200000)",
    ),
    "max-file-bytes": SettingSpec(
        "max_file_bytes",
        int,
        1,
        1e8,
        "largest file read, in bytes (10000000; command line only)",
    ),
    "max-depth": SettingSpec(
        "max_depth",
        int,
        1,
        300,
        "most levels of nested lists in a file (200; command line only; at "
        "most 300, which later passes can still walk)",
    ),
    "any-knowledge-file": SettingSpec(
        "any_knowledge_file",
        int,
        0,
        1,
        "0: a knowledge file a problem names must be a regular .pug file "
        "(symbolic links resolved); 1: any regular file (0; command line only)",
    ),
    "plan-samples": SettingSpec(
        "plan_samples",
        int,
        0,
        1e6,
        "0: mental simulation is deterministic (a distribution gives its "
        "nominal value); K >= 1: every candidate the planners compare is also "
        "simulated K times, seeded, sampling the knowledge's distributions and "
        "the plan-*-noise settings, and compared by expected average utility (0)",
    ),
    "plan-seed": SettingSpec(
        "plan_seed",
        int,
        0,
        2**53,
        "the seed of the sampled simulations; pugu run and evaluate use each "
        "run's --seed (0)",
    ),
    "plan-risk": SettingSpec(
        "plan_risk",
        float,
        0.0,
        100.0,
        "k in the sampled score: the mean of the samples' average utilities "
        "minus k standard deviations; 0: the expected average utility (0)",
    ),
    "plan-act-noise": SettingSpec(
        "plan_act_noise",
        float,
        0.0,
        1e6,
        "sampled simulations scale each written control by 1 + N(0, this), "
        "as --noise act does in a world; pugu run and evaluate set it from "
        "--noise when plan-samples is set (0)",
    ),
    "plan-dist-noise": SettingSpec(
        "plan_dist_noise",
        float,
        0.0,
        1e6,
        "sampled simulations add N(0, this) to each start ^distance, as "
        "--noise dist does in a world (0)",
    ),
    "plan-angle-noise": SettingSpec(
        "plan_angle_noise",
        float,
        0.0,
        1e6,
        "sampled simulations add N(0, this) degrees to each start ^angle, as "
        "--noise angle does in a world (0)",
    ),
}
"""Every setting by the name used in problem files and on the command line."""

SAMPLING_SETTINGS = frozenset(
    {
        "plan_samples",
        "plan_seed",
        "plan_risk",
        "plan_act_noise",
        "plan_dist_noise",
        "plan_angle_noise",
    }
)
"""The attributes of the sampling settings, which act only with plan-samples
set (reports leave them out otherwise, so unsampled output is unchanged)."""

READING_SETTINGS = frozenset({"max-file-bytes", "max-depth", "any-knowledge-file"})
"""Settings that bound how files are read: given on the command line only."""


def apply_settings(
    base: Settings,
    pairs: Iterable[tuple[str, Value, Span | None]],
    *,
    from_file: bool = False,
) -> Settings:
    """`base` with each ``(name, value, span)`` applied, checked by name and range.

    A name is either a setting of `SETTINGS` or one of the parameters already
    present in ``base.parameters`` (declared by the knowledge file). With
    `from_file` (a problem file's ``:settings``), the `READING_SETTINGS` are
    refused.
    """
    changes: dict[str, object] = {}
    parameters = dict(base.parameters)
    for name, value, span in pairs:
        if from_file and name in READING_SETTINGS:
            raise PugScenarioError(
                f"setting {name} bounds how files are read, so a file cannot set "
                f"it: expected --set {name}=VALUE on the command line",
                span,
            )
        if name in SETTINGS:
            spec = SETTINGS[name]
            changes[spec.attribute] = _convert(name, spec, value, span)
        elif name in parameters:
            parameters[name] = _parameter_value(name, parameters[name], value, span)
        else:
            names = [*SETTINGS, *sorted(parameters)]
            near = suggest(name.replace("_", "-"), names) or suggest(name, names)
            raise PugScenarioError(
                f"unknown setting {name!r}: expected one of {', '.join(names)}{near}",
                span,
            )
    return replace(base, parameters=MappingProxyType(parameters), **changes)  # type: ignore[arg-type]


def _convert(name: str, spec: SettingSpec, value: Value, span: Span | None) -> object:
    number = _number(name, value, span)
    if spec.kind is int and number != int(number):
        raise PugScenarioError(
            f"setting {name} must be a whole number, found {value}", span
        )
    if not spec.low <= number <= spec.high:
        raise PugScenarioError(
            f"setting {name} = {value} is out of range: expected {spec.low:g} to "
            f"{spec.high:g}",
            span,
        )
    return int(number) if spec.kind is int else float(number)


def _parameter_value(name: str, old: Value, value: Value, span: Span | None) -> Value:
    if isinstance(old, float):
        return _number(name, value, span)
    return value


def _number(name: str, value: Value, span: Span | None) -> float:
    if isinstance(value, str):  # from --set: the language's number grammar
        try:
            number = number_value(value)
        except BadNumber as error:
            expected = error.expected
            if expected.startswith("at most"):
                expected = f"a number of {expected} characters"
            elif expected != "a finite number":
                expected = f"a number ({expected})"
            raise PugScenarioError(
                f"setting {name} = {value!r}: expected {expected}", span
            ) from None
    else:
        number = value
    if not math.isfinite(number):
        raise PugScenarioError(
            f"setting {name} = {value!r}: expected a finite number", span
        )
    return number


def parse_assignment(text: str) -> tuple[str, str]:
    """``NAME=VALUE`` from the command line, as a pair of strings."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip() or not value.strip():
        raise PugScenarioError(f"bad --set {text!r}: expected NAME=VALUE")
    return name.strip(), value.strip()
