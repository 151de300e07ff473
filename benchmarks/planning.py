"""Planning: the paper's scenarios end to end, and plan selection with more sensors.

Each shipped rover scenario is loaded (read, checked, compiled) and planned;
the median of several runs is reported for planning alone and for loading
and planning together. Plan selection is then scaled from 2 to 8 sensors,
each to be delivered to its own target site (three motion plans per
delivery, so the motion-plan limit is raised to three per sensor), reporting
time, task-planner nodes, simulations and simulated states, and the growth
law: the exponent k of a least-squares fit of ``log y = k log N + c`` for
the planning time and for the time per simulated state (`exponent`).
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path

from benchmarks.timing import median_seconds
from pugu.domains import DOMAINS_DIR, resolve
from pugu.kb.load import load_problem
from pugu.plans import PlanResult
from pugu.task import plan_task

SCENARIOS = ("navigation", "obstacles", "delivery", "selection")


@dataclass(frozen=True, slots=True)
class Row:
    """One planning run's figures (seconds are medians)."""

    name: str
    seconds: float
    load_and_plan: float
    result: PlanResult


def _load_and_plan(path: Path) -> PlanResult:
    return plan_task(load_problem(path))


def scenarios(rounds: int = 7) -> list[Row]:
    """Every paper scenario, planned end to end."""
    rows: list[Row] = []
    for name in SCENARIOS:
        path = resolve(f"rover/{name}")
        problem = load_problem(path)
        rows.append(
            Row(
                name,
                median_seconds(partial(plan_task, problem), rounds),
                median_seconds(partial(_load_and_plan, path), rounds),
                plan_task(problem),
            )
        )
    return rows


def selection_text(sensors: int) -> str:
    """A selection scenario: `sensors` held sensors, each for its own site."""
    objects, held, goals = [], [], []
    for index in range(1, sensors + 1):
        distance = 1.0 + index
        angle = 50.0 + 20.0 * (index - 1) if index % 2 else -(10.0 + 20.0 * index)
        objects.append(
            f"(object ^id O{index} ^type target ^distance {distance} "
            f"^angle {angle} ^radius 0.4)"
        )
        held.append(
            f"(sensor ^id S{index} ^distance 0.0 ^angle 0.0 ^radius 0.05 ^held 1.0)"
        )
        goals.append(f"(sensor-at ^id (S{index} O{index}))")
    knowledge = (DOMAINS_DIR / "rover" / "rover.pug").resolve()
    return f"""(scenario selection-{sensors}
  :knowledge ("{knowledge}")
  :percepts ((robot ^id R1 ^radius 0.15)
             {" ".join(objects)}
             {" ".join(held)})
  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0))
             (sensor ^grip-rate (-1.0 1.0)))
  :goals ({" ".join(goals)})
  :settings ((max-motion-plans {max(8, 3 * sensors)})))
"""


SENSORS = (2, 3, 4, 5, 6, 7, 8)
"""The sensor counts of the plan-selection table."""


def selection(counts: tuple[int, ...] = SENSORS, rounds: int = 5) -> list[Row]:
    """Plan selection with 2 to 8 sensors (at the default max-solutions)."""
    rows: list[Row] = []
    with tempfile.TemporaryDirectory() as folder:
        for sensors in counts:
            path = Path(folder) / f"selection-{sensors}.pug"
            path.write_text(selection_text(sensors), encoding="utf-8")
            problem = load_problem(path)
            rows.append(
                Row(
                    f"{sensors} sensors",
                    median_seconds(partial(plan_task, problem), rounds),
                    median_seconds(partial(_load_and_plan, path), rounds),
                    plan_task(problem),
                )
            )
    return rows


def exponent(xs: Sequence[float], ys: Sequence[float]) -> float:
    """The slope of the least-squares line through ``(log x, log y)``."""
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    num = sum((a - mx) * (b - my) for a, b in zip(lx, ly, strict=True))
    return num / sum((a - mx) ** 2 for a in lx)


def growth(counts: Sequence[int], rows: Sequence[Row]) -> tuple[float, float]:
    """The fitted exponents of planning time and of time per state against N."""
    seconds = [r.seconds for r in rows]
    per_state = [r.seconds / r.result.stats.simulated_states for r in rows]
    return exponent(counts, seconds), exponent(counts, per_state)
