"""Task planning on discrete and mixed problems, against independent optima (issue 19).

Each blocks-world and gripper problem shipped in ``pugu/domains`` is planned
in each search mode (a list of settings overrides, applied like ``--set``);
the best plan's primary intentions are replayed in the problem's STRIPS
model (`benchmarks.strips`), and its length is compared with the optimum the
model's breadth-first solver finds. The continuous ordering problems
(``waypoints``) have no such model: their best plan's average utility is
compared with the best goal order found by brute force with pugu itself
(`benchmarks.orders`). A mode whose settings this pugu does not know is
reported as not available.

Entry points: `run`, `rows`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

from benchmarks import orders, strips
from pugu.domains import resolve
from pugu.errors import PugScenarioError
from pugu.kb.load import Problem, load_problem
from pugu.lang.syntax import Value
from pugu.plans import PlanResult
from pugu.settings import apply_settings
from pugu.task import plan_task

MODES: tuple[tuple[str, dict[str, Value]], ...] = (
    ("paper", {"utility-guided": 0, "forward-search-depth": 0}),
    ("paper+fallback", {"utility-guided": 0}),
    ("guided", {"utility-guided": 1, "forward-search-depth": 0}),
    ("guided+fallback", {"utility-guided": 1}),
    ("deepening", {"utility-guided": 2, "forward-search-depth": 0}),
    ("deepening+forward", {"utility-guided": 2}),
    ("default", {}),
)
"""The search modes: a name and the settings it overrides (the paper's order,
utility-guided order, iterative deepening; with and without forward chaining)."""

DISCRETE: tuple[str, ...] = tuple(strips.PROBLEMS)
"""The discrete problems, by shipped name (each has a STRIPS model)."""

ORDERING: tuple[str, ...] = ("waypoints/three-sites", "waypoints/four-sites")
"""The continuous ordering problems, by shipped name."""


@dataclass(frozen=True, slots=True)
class Row:
    """One problem planned in one mode (`result` None: mode not available)."""

    problem: str
    mode: str
    reference: str  # the optimum: a plan length, or the best order's utility
    result: PlanResult | None
    valid: str  # the replay's verdict, "-" without a plan or a model
    length: int | None  # motion plans in the best plan


def with_mode(problem: Problem, overrides: dict[str, Value]) -> Problem | None:
    """The problem with a mode's settings, or None when one is unknown."""
    pairs = [(name, value, None) for name, value in overrides.items()]
    try:
        return replace(problem, settings=apply_settings(problem.settings, pairs))
    except PugScenarioError:
        return None


def _intentions(result: PlanResult) -> list[strips.Intention]:
    plan = result.plans[0]
    return [(m.primary.skill, m.primary.args) for m in plan.motion_plans]


def _verdict(model: strips.StripsProblem, result: PlanResult) -> str:
    if not result.plans:
        return "-"
    check = strips.replay(model, _intentions(result))
    if check.valid:
        return "valid"
    unmet = len(model.goals - strips.final_state(model, _intentions(result)))
    if check.steps == len(result.plans[0].motion_plans):
        return f"invalid: {unmet} goals unmet"
    return f"invalid at step {check.steps + 1}"


def discrete_rows(name: str) -> list[Row]:
    """One discrete problem in every mode."""
    model = strips.PROBLEMS[name]
    optimum = strips.solve(model)
    reference = "none" if optimum is None else str(len(optimum))
    return _rows(name, reference, lambda result: _verdict(model, result))


def ordering_rows(name: str) -> list[Row]:
    """One ordering problem in every mode, against its best goal order."""
    best = orders.best_order(load_problem(resolve(name)))
    reference = f"{best.average_utility:.4f} (best order)"
    return _rows(name, reference, lambda result: "no model")


def _rows(name: str, reference: str, verdict: Callable[[PlanResult], str]) -> list[Row]:
    """One problem planned in every mode, each result with its verdict."""
    problem = load_problem(resolve(name))
    found: list[Row] = []
    for mode, overrides in MODES:
        moded = with_mode(problem, overrides)
        if moded is None:
            found.append(Row(name, mode, reference, None, "-", None))
            continue
        result = plan_task(moded)
        length = len(result.plans[0].motion_plans) if result.plans else None
        found.append(Row(name, mode, reference, result, verdict(result), length))
    return found


def run() -> list[Row]:
    """Every benchmark problem in every mode."""
    found: list[Row] = []
    for name in DISCRETE:
        found += discrete_rows(name)
    for name in ORDERING:
        found += ordering_rows(name)
    return found


HEADER = [
    "problem",
    "mode",
    "status",
    "complete",
    "replay",
    "length",
    "optimum",
    "avg utility",
    "nodes",
    "simulations",
    "simulated states",
    "CPU ms",
]
"""The columns of the benchmark table."""


def rows(found: list[Row]) -> list[list[str]]:
    """The table's rows: one per problem and mode."""
    lines: list[list[str]] = []
    for row in found:
        head = [row.problem, row.mode]
        result = row.result
        if result is None:
            lines.append([*head, "mode not available", *["-"] * 3, row.reference])
            lines[-1] += ["-"] * (len(HEADER) - len(lines[-1]))
            continue
        best = result.plans[0] if result.plans else None
        s = result.stats
        lines.append(
            [
                *head,
                result.status.value,
                "-" if best is None else ("yes" if best.complete else "no"),
                row.valid,
                "-" if row.length is None else str(row.length),
                row.reference,
                "-" if best is None else f"{best.average_utility:.4f}",
                str(s.nodes),
                str(s.simulations),
                str(s.simulated_states),
                f"{s.seconds * 1e3:.0f}",
            ]
        )
    return lines
