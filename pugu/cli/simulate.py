"""``pugu simulate SCENARIO --intention ...``: one mental simulation, step by step."""

from __future__ import annotations

from typing import Any

import click
from rich.console import Console

from pugu.cli.options import emit_json, inputs, json_option, load, set_option
from pugu.errors import PugScenarioError
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.mind.intentions import Intention, parse_intention, parse_target, target_of
from pugu.processing import initial_percepts
from pugu.simulate import Step, problem_goals, trajectory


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
@json_option
def simulate_command(
    scenario: str,
    intentions: tuple[str, ...],
    target: str | None,
    sets: tuple[str, ...],
    as_json: bool,
) -> int:
    """Simulate INTENTIONS from SCENARIO's initial state.

    Exit 0 when the target is satisfied, 1 when the run stops without it,
    2 on bad input.
    """
    problem = load(scenario, sets)
    parsed = [parse_intention(text, problem.kb) for text in intentions]
    goal = parse_target(target) if target else _primary_target(problem.kb, parsed[0])
    steps = list(trajectory(problem, initial_percepts(problem), parsed, goal))
    utility = sum(e.value for s in steps for e in s.utilities)
    satisfied = steps[-1].state.satisfied(
        goal.key, problem.settings.satisfaction_threshold, goal.negated
    )
    negative = [e for s in steps for e in s.utilities if e.value < 0]
    if as_json:
        emit_json(
            {
                "scenario": problem.name,
                "inputs": inputs(problem),
                "intentions": [i.text() for i in parsed],
                "target": goal.text(),
                "goals": [g.text() for g in problem_goals(problem)],
                "steps": len(steps),
                "satisfied": satisfied,
                "utility": utility,
                "average_utility": utility / len(steps),
                "negative_utility": [
                    {
                        "step": e.step,
                        "motive": e.motive,
                        "belief": e.to_json()["belief"],
                    }
                    for e in negative
                ],
                "states": [_state_json(s) for s in steps],
            }
        )
    else:
        _print_summary(parsed, goal.text(), steps, satisfied, utility, len(negative))
    return 0 if satisfied else 1


def _primary_target(kb: KnowledgeBase, intention: Intention) -> Any:
    skill = kb.skill(intention.skill)
    if skill is None:
        raise PugScenarioError(f"unknown skill {intention.skill!r}")
    return target_of(skill, intention.args)


def _state_json(step: Step) -> dict[str, Any]:
    return {
        "step": step.index,
        "percepts": [p.to_json() for p in step.state.percepts.items],
        "beliefs": [b.to_json() for b in step.state.beliefs],
        "controls": [
            {"type": kind, "id": ident, "attribute": attr, "value": value}
            for (kind, ident, attr), value in step.controls
        ],
        "active": [
            {"intention": a.intention.text(), "mismatch": a.mismatch}
            for a in step.active
        ],
        "utilities": [e.to_json() for e in step.utilities],
    }


def _print_summary(
    intentions: list[Intention],
    target: str,
    steps: list[Step],
    satisfied: bool,
    utility: float,
    negatives: int,
) -> None:
    console = Console(highlight=False)
    console.print(f"intentions: {' '.join(i.text() for i in intentions)}")
    console.print(f"target:     {target}")
    console.print(
        f"steps: {len(steps)}  satisfied: {'yes' if satisfied else 'no'}  "
        f"utility: {utility:g}  average: {utility / len(steps):.4f}  "
        f"negative-utility states: {negatives}"
    )
    final = steps[-1].state
    console.print("final beliefs:")
    for belief in final.beliefs:
        console.print(f"  {belief.text()}  {belief.veracity:.4f}")
