"""Sampled mental simulation (paper section 7): the draws of one sampled future.

A `Sampler` is what one sampled trajectory draws from: a distribution
written as a control's or a change's value (``(gaussian MEAN SD)``,
``(uniform LOW HIGH)``, `pugu.kb.model.Spread`) gives a draw instead of its
nominal value, every written control is scaled by ``1 + N(0, act)`` (the
actuation noise of a world, ``plan-act-noise``) and the start state's
``^distance`` and ``^angle`` values get ``N(0, dist)`` and ``N(0, angle)``
(its perception noise, ``plan-dist-noise`` and ``plan-angle-noise``), as
does, each cycle, the state the intentions' controls are computed from (the
agent acts on what it perceives; motives and targets score the state as it
is).

Sample `index` of a planning call draws from generators seeded by
``plan-seed`` and `index` alone, so every candidate is compared on the same
random numbers (common random numbers), and a result never depends on the
order or the worker that simulates it. The start state and the cycles draw
from separate generators, so the start of sample `index` is the same for
every candidate whatever its cycles draw.

Entry points: `Sampler`, `SampleStats`, `combined`, `trace_samples`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

from pugu.errors import PugEvaluationError
from pugu.kb.model import Spread
from pugu.lang.syntax import Value
from pugu.mind.beliefs import BeliefKey, Percept
from pugu.mind.state import EntityAttr, Percepts
from pugu.perturb import actuated, wrapped
from pugu.records import record
from pugu.settings import Settings
from pugu.trace.events import MotionSampled
from pugu.trace.tracer import Tracer

if TYPE_CHECKING:
    import random

WAIT = 20
"""Still cycles in a row after which a sampled future with perception noise
stops (as execution lets a motion plan run 20 cycles past its prediction)."""


class Sampler:
    """The seeded draws of one sampled trajectory."""

    __slots__ = ("act", "angle", "dist", "random", "start_random", "still")

    def __init__(self, settings: Settings, index: int) -> None:
        import random  # only a sampled run draws: planning's start-up skips it

        seed = f"pugu plan-seed {settings.plan_seed} sample {index}"
        self.random = random.Random(f"{seed} cycles")
        self.start_random = random.Random(f"{seed} start")
        self.act = settings.plan_act_noise
        self.dist = settings.plan_dist_noise
        self.angle = settings.plan_angle_noise
        self.still = 0

    def waits(self, still: bool) -> bool:
        """Whether a cycle in which nothing changed lets the future go on.

        With perception noise the agent perceives afresh each cycle, so a
        still cycle (a skill whose conditions it did not see hold) need not
        be the last: up to `WAIT` still cycles in a row, the future goes on
        from the same state.
        """
        self.still = self.still + 1 if still else 0
        return still and self.perceives and self.still <= WAIT

    def draw(self, spread: Spread, env: Mapping[str, Value], mismatch: float) -> float:
        """A draw from `spread`, its parameters evaluated under `env`."""
        first = _number(spread.first(env, mismatch), spread.kind)
        second = _number(spread.second(env, mismatch), spread.kind)
        if spread.kind == "gaussian":
            if not second >= 0.0:
                raise PugEvaluationError(
                    f"gaussian given the standard deviation {second}: expected "
                    "a number of at least 0"
                )
            return first if second == 0.0 else self.random.gauss(first, second)
        if not first <= second:
            raise PugEvaluationError(
                f"uniform given the bounds {first} and {second}: expected the "
                "low bound first"
            )
        return first if first == second else self.random.uniform(first, second)

    def actuated(self, values: dict[EntityAttr, float]) -> dict[EntityAttr, float]:
        """Written controls as executed: each non-zero one scaled by 1 + N(0, act)."""
        if self.act == 0.0:
            return values
        return {
            key: actuated(value, self.act, self.random) for key, value in values.items()
        }

    @property
    def perceives(self) -> bool:
        """Whether there is perception noise to draw."""
        return self.dist > 0.0 or self.angle > 0.0

    def perceived(self, start: Percepts) -> Percepts:
        """The start state as it may be: perception noise drawn for it."""
        return self._noisy(start, self.start_random)

    def seen(self, percepts: Percepts) -> Percepts:
        """A cycle's state as the agent perceives it, which its controls follow."""
        return self._noisy(percepts, self.random)

    def _noisy(self, percepts: Percepts, rng: random.Random) -> Percepts:
        """`percepts` with perception noise on every ``^distance`` and ``^angle``.

        As in a world: an entity at distance 0 (held, or at the robot's
        centre) is left exact, a distance stays at least 0, and an angle is
        brought into (-180, 180]. Distance is drawn before angle.
        """
        if not self.perceives:
            return percepts
        made = []
        for percept in percepts.items:
            distance = percept.attr("distance")
            angle = percept.attr("angle")
            if not _numeric(distance) or not _numeric(angle) or distance == 0.0:
                made.append(percept)
                continue
            assert isinstance(distance, float | int) and isinstance(angle, float | int)
            values = dict(percept.attrs)
            values["distance"] = max(0.0, distance + _gauss(rng, self.dist))
            values["angle"] = wrapped(angle + _gauss(rng, self.angle))
            made.append(Percept.make(percept.kind, percept.ident, values))
        return Percepts.of(made)


def _gauss(rng: random.Random, sd: float) -> float:
    return rng.gauss(0.0, sd) if sd > 0.0 else 0.0


def _numeric(value: object) -> bool:
    return isinstance(value, float | int) and not isinstance(value, bool)


def _number(value: Value | bool, kind: str) -> float:
    if isinstance(value, str):
        raise PugEvaluationError(
            f"{kind} given the symbol {value!r}: expected a number"
        )
    return float(value)


@record(kw_only=True)
class SampleStats:
    """What K sampled futures of one candidate say.

    `averages` and `utilities` hold each sample's average utility and
    utility, `steps` its states, `reached` whether it reached the target,
    `costly` the negative-utility beliefs (their texts) that cost it
    utility; `satisfied` and `negative` count them over the samples, and
    `sources` gives each such belief with the earliest step it did so in
    any sample, earliest first. `score` is what the planners compare: the
    mean average utility minus ``plan-risk`` standard deviations.
    """

    averages: tuple[float, ...]
    utilities: tuple[float, ...]
    steps: tuple[int, ...]
    reached: tuple[bool, ...]
    costly: tuple[frozenset[str], ...]
    sources: tuple[tuple[BeliefKey, int], ...] = ()
    risk: float = 0.0

    @property
    def satisfied(self) -> int:
        """How many samples reached the target."""
        return sum(self.reached)

    @property
    def negative(self) -> tuple[tuple[str, int], ...]:
        """Per negative-utility belief, in how many samples it cost utility."""
        counts: dict[str, int] = {}
        for beliefs in self.costly:
            for belief in beliefs:
                counts[belief] = counts.get(belief, 0) + 1
        return tuple(sorted(counts.items()))

    @property
    def count(self) -> int:
        """How many futures were sampled."""
        return len(self.averages)

    @property
    def mean(self) -> float:
        """The expected average utility."""
        return math.fsum(self.averages) / len(self.averages)

    @property
    def spread(self) -> float:
        """The standard deviation of the samples' average utilities (0 for one)."""
        return _deviation(self.averages)

    @property
    def score(self) -> float:
        """The risk-aware score: mean minus `risk` standard deviations."""
        return self.mean - self.risk * self.spread if self.risk else self.mean

    def to_json(self) -> dict[str, Any]:
        """The figures reports give: samples, mean, spread, score, risks."""
        return {
            "samples": self.count,
            "expected_average_utility": self.mean,
            "average_utility_sd": self.spread,
            "score": self.score,
            "satisfied": self.satisfied,
            "negative": [{"belief": b, "samples": n} for b, n in self.negative],
        }


def _deviation(values: Sequence[float]) -> float:
    if len(values) < 2:
        return 0.0
    mean = math.fsum(values) / len(values)
    return math.sqrt(math.fsum((v - mean) ** 2 for v in values) / (len(values) - 1))


def combined(parts: Sequence[SampleStats]) -> SampleStats:
    """A task plan's samples from its motion plans': sample j joins theirs.

    Sample j of the plan is the j-th sample of each motion plan (the same
    seeds): its utility is their sum, its average that over their states; it
    reaches the plan's targets if each of them reaches its own, and its
    costly beliefs are all of theirs. (Each motion plan's samples start from
    its deterministic start state, so a sample's error does not carry over
    from one motion plan to the next.)
    """
    utilities = tuple(
        math.fsum(column) for column in zip(*(p.utilities for p in parts), strict=True)
    )
    steps = tuple(sum(column) for column in zip(*(p.steps for p in parts), strict=True))
    reached = tuple(all(c) for c in zip(*(p.reached for p in parts), strict=True))
    costly = tuple(
        frozenset().union(*c) for c in zip(*(p.costly for p in parts), strict=True)
    )
    return SampleStats(
        averages=tuple(u / n for u, n in zip(utilities, steps, strict=True)),
        utilities=utilities,
        steps=steps,
        reached=reached,
        costly=costly,
        sources=tuple(s for p in parts for s in p.sources),
        risk=parts[0].risk,
    )


def trace_samples(
    tracer: Tracer, of: str, intentions: tuple[str, ...], stats: SampleStats | None
) -> None:
    """A `MotionSampled` event after `of`'s event, when a run was sampled.

    For ``base`` (the set a repair attempt extends), before its candidates.
    """
    if stats is None or not tracer.active:
        return
    figures = stats.to_json()
    tracer.emit(
        MotionSampled(
            of=of,
            intentions=intentions,
            samples=figures["samples"],
            expected_average_utility=figures["expected_average_utility"],
            average_utility_sd=figures["average_utility_sd"],
            score=figures["score"],
            satisfied=figures["satisfied"],
            negative=tuple(figures["negative"]),
        )
    )
