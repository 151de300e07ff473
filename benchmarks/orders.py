"""The best goal order of a continuous ordering problem, by brute force with pugu.

The continuous dynamics (the rover's) have no model independent of pugu, so
the reference for the ``waypoints`` problems is pugu's own mental
simulation: each order of the problem's goals is planned with
``max-solutions`` 1, in the paper's depth-first order where that mode
exists, so that means-ends analysis pursues the goals in that order; the
best order is the one whose first plan has the highest average utility.

Entry point: `best_order`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from itertools import permutations

from pugu.errors import PugScenarioError
from pugu.kb.load import Problem
from pugu.lang.syntax import Value
from pugu.settings import Settings, apply_settings
from pugu.task import plan_task

PAPER: dict[str, Value] = {"utility-guided": 0, "forward-search-depth": 0}
"""The overrides of the paper's depth-first mode (see `benchmarks.tasks.MODES`)."""


@dataclass(frozen=True, slots=True)
class Order:
    """One goal order and the average utility of its first plan."""

    goals: tuple[str, ...]  # the goals' texts, in the order planned
    average_utility: float
    complete: bool


def _first_plan_settings(settings: Settings) -> Settings:
    """`settings` with one solution wanted, in the paper's mode if it exists."""
    single = apply_settings(settings, [("max-solutions", 1, None)])
    try:
        return apply_settings(single, [(k, v, None) for k, v in PAPER.items()])
    except PugScenarioError:
        return single


def orders(problem: Problem) -> list[Order]:
    """Every order of the problem's goals, each planned for one solution."""
    settings = _first_plan_settings(problem.settings)
    found: list[Order] = []
    for goals in permutations(problem.goals):
        result = plan_task(replace(problem, goals=goals, settings=settings))
        texts = tuple(g.text for g in goals)
        if result.plans:
            best = result.plans[0]
            found.append(Order(texts, best.average_utility, best.complete))
        else:
            found.append(Order(texts, float("-inf"), False))
    return found


def best_order(problem: Problem) -> Order:
    """The complete order with the highest average utility (the first on a tie)."""
    complete = [o for o in orders(problem) if o.complete]
    if not complete:
        raise ValueError(f"no goal order of {problem.name} gives a complete plan")
    return max(complete, key=lambda o: o.average_utility)
