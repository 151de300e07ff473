"""Timing side by side: medians and ratios measured in the same run.

Machines here are noisy, so each comparison alternates its contenders round
by round (A, B, A, B, ...) and reports each one's median time and the median
of the per-round ratios, which a slow moment affects on both sides alike.
Times are this process's CPU time (`time.process_time`), which other
processes on a busy machine disturb less than wall-clock time.
"""

from __future__ import annotations

import gc
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Timing:
    """Median seconds per call of each contender, and median ratios to the first."""

    names: tuple[str, ...]
    seconds: tuple[float, ...]
    ratios: tuple[float, ...]  # contender i over contender 0, per round, median
    samples: tuple[tuple[float, ...], ...] = ()  # each contender's seconds per round

    def ratio(self, over: int, under: int) -> float:
        """The median of the per-round ratios of contender `over` to `under`."""
        pairs = zip(self.samples[over], self.samples[under], strict=True)
        return statistics.median(a / b for a, b in pairs)


def _once(function: Callable[[], object], inner: int) -> float:
    start = time.process_time()
    for _ in range(inner):
        function()
    return (time.process_time() - start) / inner


def compare(
    contenders: Sequence[tuple[str, Callable[[], object]]],
    rounds: int = 7,
    budget: float = 0.05,
) -> Timing:
    """Time each contender `rounds` times, alternating, after one warm-up call.

    Each timed sample repeats the call until it lasts about `budget` seconds
    (the count is fixed from the warm-up of the slowest contender), so fast
    calls are not lost in the clock's resolution.
    """
    warm = [_once(function, 1) for _, function in contenders]
    inner = max(1, int(budget / max(max(warm), 1e-9)))
    samples: list[list[float]] = [[] for _ in contenders]
    gc.collect()
    for _ in range(rounds):
        for index, (_, function) in enumerate(contenders):
            samples[index].append(_once(function, inner))
    base = samples[0]
    ratios = tuple(
        statistics.median(s / b for s, b in zip(row, base, strict=True))
        for row in samples
    )
    return Timing(
        names=tuple(name for name, _ in contenders),
        seconds=tuple(statistics.median(row) for row in samples),
        ratios=ratios,
        samples=tuple(tuple(row) for row in samples),
    )


def median_seconds(function: Callable[[], object], rounds: int = 7) -> float:
    """The median of `rounds` timed calls, after one warm-up call."""
    function()
    return statistics.median(_once(function, 1) for _ in range(rounds))
