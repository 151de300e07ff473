"""``pugu plan SCENARIO``: task planning, printed as the paper's Table 3."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from pugu.cli.options import (
    emit_json,
    inputs,
    json_option,
    load,
    quiet_option,
    set_option,
)
from pugu.cli.tracing import finish, run_trace, settings_json, trace_option
from pugu.kb.load import Problem
from pugu.plans import PlanResult, PlanStatus, TaskPlan
from pugu.ranking import sampled_json
from pugu.task import plan_task
from pugu.trace.render import (
    node_json,
    outcome_json,
    outcome_lines,
    plan_heading,
    render_plan,
    result_summary,
    sampled_lines,
)

EXIT_CODES = {
    PlanStatus.SOLVED: 0,
    PlanStatus.PARTIAL: 1,
    PlanStatus.NO_PLAN: 1,
    PlanStatus.LIMIT_REACHED: 3,
}


@click.command("plan")
@click.argument("scenario")
@set_option
@quiet_option
@trace_option
@json_option
@click.option(
    "--detail",
    is_flag=True,
    help="Show veracities, attributes, steps and utilities, and what holds at "
    "each plan's end.",
)
def plan_command(
    scenario: str,
    sets: tuple[str, ...],
    trace_path: Path | None,
    as_json: bool,
    detail: bool,
    quiet: bool,
) -> int:
    """Find and rank task plans for SCENARIO's goals.

    Exit 0 solved; 1 partial or no plan; 2 bad input; 3 a limit was reached.
    """
    problem = load(scenario, sets, quiet)
    with run_trace(trace_path, "plan", problem) as tracer:
        result = plan_task(problem, tracer)
        finish(tracer, result.status.value, _stats(result, timed=False, limit=True))
    threshold = problem.settings.satisfaction_threshold
    why = _why(problem, result)
    if as_json:
        emit_json(
            {
                "scenario": problem.name,
                "inputs": inputs(problem),
                "settings": settings_json(problem),
                "status": result.status.value,
                "limit": result.limit,
                "plans": [
                    _plan_json(rank, plan, threshold)
                    for rank, plan in enumerate(result.plans, 1)
                ],
                "stats": _stats(result, timed=True),
                **({"why": why} if why else {}),
            },
            problem,
        )
    else:
        _print(result, threshold, detail)
        for line in why:
            click.echo(line, err=True)
    return EXIT_CODES[result.status]


def _stats(result: PlanResult, timed: bool, limit: bool = False) -> dict[str, Any]:
    stats: dict[str, Any] = {
        "nodes": result.stats.nodes,
        "simulations": result.stats.simulations,
        "simulated_states": result.stats.simulated_states,
    }
    if result.stats.sampled_states:
        stats["sampled_states"] = result.stats.sampled_states
    if timed:
        stats["seconds"] = result.stats.seconds
    if limit:
        stats["limit"] = result.limit
    return stats


def _plan_json(rank: int, plan: TaskPlan, threshold: float) -> dict[str, Any]:
    return {
        "rank": rank,
        "complete": plan.complete,
        "average_utility": plan.average_utility,
        "utility": plan.utility,
        "steps": plan.steps,
        "motion_plans": [
            {
                "intentions": [i.text() for i in m.intentions],
                "target": m.target.text(),
                "steps": m.steps,
                "utility": m.utility,
                **sampled_json(m),
            }
            for m in plan.motion_plans
        ],
        "tree": node_json(plan.root, threshold),
        **outcome_json(plan),
        **sampled_json(plan),
    }


def _print(result: PlanResult, threshold: float, detail: bool) -> None:
    for rank, plan in enumerate(result.plans, 1):
        click.echo(plan_heading(plan, rank))
        for line in sampled_lines(plan):
            click.echo(line)
        click.echo(render_plan(plan, threshold, detail))
        if detail:
            click.echo("\n".join(outcome_lines(plan)))
        click.echo("")
    click.echo(result_summary(result))


def _why(problem: Problem, result: PlanResult) -> list[str]:
    """Why `result` is not solved (`pugu.shortfall`, imported only then)."""
    if result.status is PlanStatus.SOLVED:
        return []
    from pugu.shortfall import shortfall  # a solved plan's start-up skips it

    return shortfall(problem, result)
