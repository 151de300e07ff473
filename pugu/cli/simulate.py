"""``pugu simulate SCENARIO --intention ...``: one mental simulation, step by step.

``--plan PLAN.json`` replays a saved plan instead: its motion plans are
simulated in order, each from the previous one's final state
(`pugu.cli.replay`). ``--json`` lists each negative-utility event (its
step, motive, belief, the belief's entities and the value) and, grouped by
source, ``negative_sources``: ``(approaching ^id (R1 O1))`` from step 5,
-80 over 4 states, says the run came too close to O1.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import click
from rich.console import Console

from pugu.applies import why_still
from pugu.cli.options import (
    emit_json,
    inputs,
    json_option,
    load,
    quiet_option,
    set_option,
)
from pugu.cli.replay import (
    Replayed,
    SavedPlan,
    check_replay,
    plan_options,
    read_plan,
    replay,
)
from pugu.cli.tracing import finish, run_trace, trace_option
from pugu.errors import PugScenarioError
from pugu.inference import infer
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.load import Problem
from pugu.mind.beliefs import key_text
from pugu.mind.intentions import Intention, Target, target_of
from pugu.notation import parse_target, scenario_intention
from pugu.processing import initial_percepts
from pugu.simulation import (
    Ending,
    Simulation,
    Step,
    problem_goals,
    summarize,
    trajectory,
)
from pugu.trace.events import source_summary


@click.command("simulate")
@click.argument("scenario")
@click.option(
    "--intention",
    "intentions",
    multiple=True,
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
@plan_options
@set_option
@quiet_option
@trace_option
@json_option
def simulate_command(
    scenario: str,
    intentions: tuple[str, ...],
    target: str | None,
    plan_path: Path | None,
    rank: int,
    sets: tuple[str, ...],
    trace_path: Path | None,
    as_json: bool,
    quiet: bool,
) -> int:
    """Simulate INTENTIONS (or a saved --plan) from SCENARIO's initial state.

    Exit 0 when the target (every target, for a plan) is satisfied, 1 when
    the run stops without it, 2 on bad input.
    """
    if plan_path is not None and (intentions or target):
        raise click.UsageError(
            "--plan replays a saved plan: give no --intention or --target with it"
        )
    if plan_path is None and not intentions:
        raise click.UsageError("expected an --intention (repeatable) or --plan")
    problem = load(scenario, sets, quiet)
    if plan_path is not None:
        plan = read_plan(plan_path, problem, rank)
        return _replay_plan(problem, plan, trace_path, as_json)
    parsed = [scenario_intention(text, problem) for text in intentions]
    goal = parse_target(target) if target else _primary_target(problem.kb, parsed[0])
    start = initial_percepts(problem)
    steps = list(trajectory(problem, start, parsed, goal))
    with run_trace(trace_path, "simulate", problem) as tracer:
        result = summarize(problem, steps, start, parsed, goal, frozenset(), tracer)
        finish(tracer, result.ending.value, {"steps": result.steps})
    why = _why(problem, result)
    if as_json:
        body = _json(
            problem.name,
            inputs(problem),
            result,
            steps,
            [g.text() for g in problem_goals(problem)],
        )
        emit_json({**body, **({"why": why} if why else {})}, problem)
    else:
        _print_summary(result)
        if why:
            click.echo(f"no change: {why}", err=True)
    return 0 if result.satisfied else 1


def _why(problem: Problem, result: Simulation) -> str | None:
    """Why a run ended with no change (`why_still`), else None."""
    if result.ending is not Ending.STILL:
        return None
    threshold = problem.settings.satisfaction_threshold
    return why_still(problem.kb, result.intentions, result.final, threshold)


def _replay_plan(
    problem: Problem, plan: SavedPlan, trace_path: Path | None, as_json: bool
) -> int:
    with run_trace(trace_path, "simulate", problem) as tracer:
        replayed = replay(problem, plan.motions, tracer)
        unmet = [r.result.ending.value for r in replayed if not r.result.satisfied]
        total = sum(r.result.steps for r in replayed)
        finish(tracer, unmet[0] if unmet else "satisfied", {"steps": total})
    for note in (*plan.notes, *check_replay(plan, replayed, strict=False)):
        click.echo(note, err=True)
    utility = sum(r.result.utility for r in replayed)
    if as_json:
        emit_json(
            {
                "scenario": problem.name,
                "plan": plan.source,
                "goals": [g.text() for g in problem_goals(problem)],
                "motion_plans": [_run_json(r.result, r.steps) for r in replayed],
                "steps": total,
                "utility": utility,
                "average_utility": utility / total if total else 0.0,
                "satisfied": not unmet,
            },
            problem,
        )
    else:
        _print_replay(problem, replayed, total, utility)
    return 1 if unmet else 0


def _print_replay(
    problem: Problem, replayed: Sequence[Replayed], total: int, utility: float
) -> None:
    for number, again in enumerate(replayed, 1):
        result = again.result
        click.echo(
            f"{number}. {''.join(i.text() for i in result.intentions)}: "
            f"{result.steps} states, {result.ending.value}, utility {result.utility:g}"
        )
    reached = all(r.result.satisfied for r in replayed)
    click.echo(
        f"plan: {len(replayed)} motion plan{'' if len(replayed) == 1 else 's'}, "
        f"{total} states, utility {utility:g}, "
        f"average {utility / total if total else 0.0:.4f}; "
        + ("every target reached" if reached else "a target was not reached")
    )
    click.echo("final beliefs:")
    final = (
        replayed[-1].result.final
        if replayed  # no motion plan: the goals held at the start
        else infer(problem.kb, initial_percepts(problem), problem.settings)
    )
    for belief in final.beliefs:
        click.echo(f"  {belief.text()}  {belief.veracity:.4f}")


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
        "goals": goals,
        **_run_json(result, steps),
    }


def _run_json(result: Simulation, steps: Sequence[Step]) -> dict[str, Any]:
    return {
        "intentions": [i.text() for i in result.intentions],
        "target": result.target.text(),
        "steps": result.steps,
        "satisfied": result.satisfied,
        "ending": result.ending.value,
        "utility": result.utility,
        "average_utility": result.average_utility,
        "negative_utility": [
            {
                "step": e.step,
                "motive": e.motive,
                "belief": e.to_json()["belief"],
                "ids": list(e.key[1]),
                "value": e.value,
            }
            for e in result.negative
        ],
        "negative_sources": _sources(result),
        "states": [_state_json(s) for s in steps],
    }


def _sources(result: Simulation) -> list[dict[str, Any]]:
    """Negative utility by source: the belief (its entities), motive, total.

    ``(approaching ^id (R1 O1))`` with ids ``["R1", "O1"]``: what the run
    came too close to, from which step, for how many states, at what cost.
    """
    ids = {key_text(e.key): list(e.key[1]) for e in result.negative}
    found = source_summary(e.to_json() for e in result.negative)
    return [{**source, "ids": ids[source["belief"]]} for source in found]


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


SHOWN_EVENTS = 10
"""Most negative-utility events the summary lists (``--json`` has them all)."""


def _print_summary(result: Simulation) -> None:
    # soft_wrap: a line is never cut at the console's width (80 columns
    # when standard output is not a terminal); a terminal wraps on its own.
    console = Console(highlight=False, soft_wrap=True)
    console.print(f"intentions: {' '.join(i.text() for i in result.intentions)}")
    console.print(f"target:     {result.target.text()}")
    console.print(
        f"steps: {result.steps}  ending: {result.ending.value}  "
        f"utility: {result.utility:g}  average: {result.average_utility:.4f}  "
        f"negative-utility events: {len(result.negative)}"
    )
    for event in result.negative[:SHOWN_EVENTS]:
        console.print(f"  step {event.step}: {event.motive} {event.value:g}")
    if len(result.negative) > SHOWN_EVENTS:
        more = len(result.negative) - SHOWN_EVENTS
        console.print(f"  ... and {more} more (--json lists them all)")
    console.print("final beliefs:")
    for belief in result.final.beliefs:
        console.print(f"  {belief.text()}  {belief.veracity:.4f}")
