"""``pugu simulate SCENARIO --intention ...``: one mental simulation, step by step."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
from rich.console import Console

from pugu.cli.options import emit_json, inputs, json_option, load, set_option
from pugu.cli.tracing import finish, run_trace, trace_option
from pugu.errors import PugScenarioError
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.mind.intentions import (
    Intention,
    Target,
    parse_intention,
    parse_target,
    target_of,
)
from pugu.processing import initial_percepts
from pugu.simulate import Simulation, Step, problem_goals, summarize, trajectory


@click.command("simulate")
@click.argument("scenario")
@click.option(
    "--intention",
    "intentions",
    multiple=True,
    required=True,
    metavar="'(SKILL ENTITY ...)'",
    help="An intention; the first is primary (repeatable).",
)
@click.option(
    "--target",
    default=None,
    metavar="'(PREDICATE ^id (...))'",
    help="Stop when this belief is satisfied (default: the primary "
    "intention's target).",
)
@set_option
@trace_option
@json_option
def simulate_command(
    scenario: str,
    intentions: tuple[str, ...],
    target: str | None,
    sets: tuple[str, ...],
    trace_path: Path | None,
    as_json: bool,
) -> int:
    """Simulate INTENTIONS from SCENARIO's initial state.

    Exit 0 when the target is satisfied, 1 when the run stops without it,
    2 on bad input.
    """
    problem = load(scenario, sets)
    parsed = [parse_intention(text, problem.kb) for text in intentions]
    goal = parse_target(target) if target else _primary_target(problem.kb, parsed[0])
    start = initial_percepts(problem)
    steps = list(trajectory(problem, start, parsed, goal))
    with run_trace(trace_path, "simulate", problem) as tracer:
        result = summarize(problem, steps, start, parsed, goal, frozenset(), tracer)
        finish(tracer, result.ending.value, {"steps": result.steps})
    if as_json:
        emit_json(
            _json(
                problem.name,
                inputs(problem),
                result,
                steps,
                [g.text() for g in problem_goals(problem)],
            )
        )
    else:
        _print_summary(result)
    return 0 if result.satisfied else 1


def _primary_target(kb: KnowledgeBase, intention: Intention) -> Target:
    skill = kb.skill(intention.skill)
    if skill is None:
        raise PugScenarioError(f"unknown skill {intention.skill!r}")
    return target_of(skill, intention.args)


def _json(
    name: str,
    files: list[dict[str, str]],
    result: Simulation,
    steps: list[Step],
    goals: list[str],
) -> dict[str, Any]:
    return {
        "scenario": name,
        "inputs": files,
        "intentions": [i.text() for i in result.intentions],
        "target": result.target.text(),
        "goals": goals,
        "steps": result.steps,
        "satisfied": result.satisfied,
        "ending": result.ending.value,
        "utility": result.utility,
        "average_utility": result.average_utility,
        "negative_utility": [
            {"step": e.step, "motive": e.motive, "belief": e.to_json()["belief"]}
            for e in result.negative
        ],
        "states": [_state_json(s) for s in steps],
    }


def _state_json(step: Step) -> dict[str, Any]:
    event = step.event(0).to_json()
    return {
        "step": step.index,
        "percepts": [p.to_json() for p in step.state.percepts.items],
        "beliefs": event["beliefs"],
        "controls": event["controls"],
        "changes": event["changes"],
        "active": event["active"],
        "utilities": event["utilities"],
    }


def _print_summary(result: Simulation) -> None:
    console = Console(highlight=False)
    console.print(f"intentions: {' '.join(i.text() for i in result.intentions)}")
    console.print(f"target:     {result.target.text()}")
    console.print(
        f"steps: {result.steps}  ending: {result.ending.value}  "
        f"utility: {result.utility:g}  average: {result.average_utility:.4f}  "
        f"negative-utility events: {len(result.negative)}"
    )
    for event in result.negative[:10]:
        console.print(f"  step {event.step}: {event.motive} {event.value:g}")
    console.print("final beliefs:")
    for belief in result.final.beliefs:
        console.print(f"  {belief.text()}  {belief.veracity:.4f}")
