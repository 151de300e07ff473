"""Wide and cluttered scenes (issue 17): cost per far object, memory in clutter.

`padded_rows` plans the obstacle scenario padded with N far rocks
(`benchmarks.fields.padded`) and reports planning time, simulated states
and the cost each far object adds per simulated state,
``(t(N) - t(0)) / (N * states)``. `memory_rows` loads and plans, each in a
fresh process, the plain obstacle scenario and cluttered fields of 50
obstacles (`benchmarks.fields.cluttered`, five seeds), each with the
trajectories kept for sharing bounded by ``kept-trajectories`` at 0, the
default 4 and (in effect) unbounded, and reports each process's peak
resident memory (``VmHWM`` of ``/proc/self/status``, which, unlike
``ru_maxrss``, does not count the parent's pages the process had between
fork and exec), its planning time and the best plan's negative utility.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from functools import partial
from pathlib import Path

from benchmarks import fields
from benchmarks.timing import compare, median_seconds
from pugu.fast import simulation as fast_simulation
from pugu.kb.load import Problem, load_problem
from pugu.task import plan_task

PADDING = (0, 10, 100, 1_000, 10_000)


@dataclass(frozen=True, slots=True)
class Padded:
    """Planning the obstacle scenario with `objects` far rocks."""

    objects: int
    seconds: float
    states: int
    per_object_state: float | None  # seconds each rock adds to a state
    ratio: float  # to the plain scenario
    scalar: float | None  # seconds on the scalar loop (no columns), up to 1,000


def padded_rows(sizes: tuple[int, ...], rounds: int) -> list[Padded]:
    """Each padded scene planned alternately with the plain one (`compare`).

    The ratio to the plain scenario is the median of per-round ratios
    (three rounds at 10,000 objects). Planning uses columns for the rocks
    (`pugu.fast.columns`) from `pugu.fast.simulation.WIDE` objects on; up
    to 1,000 rocks the scene is also planned with that threshold out of
    reach (the scalar loop alone).
    """
    rows: list[Padded] = []
    with tempfile.TemporaryDirectory() as folder:
        plain = _problem(Path(folder), 0)
        for size in sizes:
            problem = _problem(Path(folder), size) if size else plain
            states = plan_task(problem).stats.simulated_states
            times = 3 if size >= 10_000 else rounds
            timing = compare(
                [
                    ("plain", partial(plan_task, plain)),
                    ("padded", partial(plan_task, problem)),
                ],
                rounds=times,
                budget=0.0,
            )
            seconds = timing.seconds[1]
            extra = None
            if size:
                extra = (seconds - timing.seconds[0]) / (size * states)
            scalar = _scalar_seconds(problem, times) if 0 < size <= 1_000 else None
            rows.append(Padded(size, seconds, states, extra, timing.ratios[1], scalar))
    return rows


def _problem(folder: Path, size: int) -> Problem:
    """The obstacle scenario with `size` far rocks, written and loaded."""
    text = fields.padded("obstacles", size, seed=1)
    return load_problem(fields.write(text, folder, f"pad{size}"))


def _scalar_seconds(problem: Problem, rounds: int) -> float:
    """Planning time with the columns' threshold out of reach."""
    wide = fast_simulation.WIDE
    fast_simulation.WIDE = 10**12
    try:
        plan_task(problem)
        return median_seconds(partial(plan_task, problem), rounds)
    finally:
        fast_simulation.WIDE = wide


KEPT = (0, 4, 1_000_000)
"""``kept-trajectories`` compared: none, the default, and (in effect) unbounded."""


@dataclass(frozen=True, slots=True)
class Memory:
    """One load-and-plan process: its scene, bound, peak memory, time and plan."""

    name: str
    kept: int  # the kept-trajectories setting
    peak_mib: float
    plan_ms: float  # CPU time of planning (median of three plans in the process)
    status: str
    negative: float  # the best plan's negative utility (0: no obstacle approached)


_PLAN = """
import json, statistics, sys, time
from dataclasses import replace
from pugu.fast import simulation as fast_simulation
from pugu.kb.load import Problem, load_problem
from pugu.task import plan_task
problem = load_problem(sys.argv[1])
settings = replace(problem.settings, kept_trajectories=int(sys.argv[2]))
problem = replace(problem, settings=settings)
seconds = []
for _ in range(3):
    started = time.process_time()
    result = plan_task(problem)
    seconds.append(time.process_time() - started)
best = result.plans[0] if result.plans else None
negative = 0.0 if best is None else sum(
    e.value for m in best.motion_plans for e in m.negative
)
peak = float("nan")
with open("/proc/self/status") as status:
    for line in status:
        if line.startswith("VmHWM:"):
            peak = int(line.split()[1]) / 1024
found = {"status": result.status.value, "negative": negative, "peak": peak,
         "ms": statistics.median(seconds) * 1000}
print(json.dumps(found))
"""


def _peak(path: Path, kept: int) -> Memory:
    """Peak resident memory of a fresh process loading and planning `path`."""
    done = subprocess.run(
        [sys.executable, "-c", _PLAN, str(path), str(kept)],
        capture_output=True,
        text=True,
        check=True,
    )
    found = json.loads(done.stdout.splitlines()[-1])
    return Memory(
        path.stem,
        kept,
        float(found["peak"]),
        float(found["ms"]),
        found["status"],
        float(found["negative"]),
    )


def memory_rows(seeds: tuple[int, ...] = (1, 2, 3, 4, 5)) -> list[Memory]:
    """Peak memory and time planning the obstacle scenario and 50-obstacle fields.

    Each scene is planned with each bound of `KEPT` on the trajectories
    kept for sharing.
    """
    with tempfile.TemporaryDirectory() as folder:
        plain = fields.write(
            fields.padded("obstacles", 0, 1), Path(folder), "obstacles"
        )
        paths = [plain] + [
            fields.write(fields.cluttered(50, seed), Path(folder), f"field-50-{seed}")
            for seed in seeds
        ]
        return [_peak(path, kept) for path in paths for kept in KEPT]
