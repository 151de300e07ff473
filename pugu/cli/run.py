"""``pugu run SCENARIO``: execute the best plan in a world, monitor, replan."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from pugu.cli.options import emit_json, json_option, load, quiet_option, set_option
from pugu.cli.signals import rearm_cpu_limit
from pugu.cli.tracing import finish, run_trace, trace_option
from pugu.cli.world_options import (
    choose,
    noise_option,
    world_file_option,
    world_option,
)
from pugu.cli.written import present, say_wrote
from pugu.errors import PugError, PugScenarioError
from pugu.execution.execute import (
    CYCLE_LIMIT,
    NO_PLAN,
    REPLAN_LIMIT,
    Execution,
    Options,
)
from pugu.execution.worlds import run_in_world
from pugu.files import refuse_inputs
from pugu.world.surprise import GRAMMAR, parse_surprise


def cycle_limit_option(function: Any) -> Any:
    """``--cycle-limit N``: most cycles an execution may take."""
    return click.option(
        "--cycle-limit",
        type=click.IntRange(1),
        default=Options().cycle_limit,
        show_default=True,
        help="Most cycles an execution may take.",
    )(function)


@click.command("run")
@click.argument("scenario")
@world_option
@world_file_option
@noise_option
@click.option("--seed", type=int, default=0, show_default=True, help="Noise seed.")
@click.option(
    "--surprise",
    "surprises",
    multiple=True,
    metavar="SPEC",
    help=f"{GRAMMAR.replace('@N', '@CYCLE')} (repeatable).",
)
@cycle_limit_option
@click.option(
    "--animate", type=click.Path(path_type=Path), help="Write an animation (GIF)."
)
@click.option(
    "-o",
    "--output",
    "output",
    type=click.Path(path_type=Path),
    help="Write a picture of the run (PNG).",
)
@set_option
@quiet_option
@trace_option
@json_option
def run_command(
    scenario: str,
    world: str,
    world_file: Path | None,
    noise: str | None,
    seed: int,
    surprises: tuple[str, ...],
    cycle_limit: int,
    animate: Path | None,
    output: Path | None,
    sets: tuple[str, ...],
    trace_path: Path | None,
    as_json: bool,
    quiet: bool,
) -> int:
    """Execute SCENARIO's best plan in a world until its goals hold.

    Exit 0 when every goal holds before the cycle limit; 1 otherwise.
    """
    if animate is not None and animate.suffix.lower() != ".gif":
        raise PugError(f"cannot animate to {animate}: expected a name ending in .gif")
    refuse_inputs([output, animate], [])  # before any work
    problem = load(scenario, sets, quiet)
    refuse_inputs([output, animate], [f.path for f in problem.files])
    chosen = choose(problem, world, world_file, noise, sets)
    if chosen.name == "knowledge" and (output is not None or animate is not None):
        raise PugScenarioError(
            f"cannot draw the run of {problem.name}: the run picture draws the "
            "rover's planar world (--world builtin or irsim), and this scenario "
            "runs in the knowledge world: draw its plan with pugu plot "
            f"{scenario} (--series for its attributes over time)"
        )
    if chosen.dynamics is not None:
        refuse_inputs([output, animate], [f.path for f in chosen.dynamics.files])
    changes = tuple(parse_surprise(text) for text in surprises)
    options = Options(cycle_limit=cycle_limit, before_planning=rearm_cpu_limit)
    with run_trace(trace_path, "run", problem) as tracer:
        result = run_in_world(
            problem,
            chosen.name,
            noise=chosen.noise,
            seed=seed,
            surprises=changes,
            options=options,
            tracer=tracer,
            dynamics=chosen.dynamics,
            profile=chosen.profile,
        )
        stats = {
            k: v
            for k, v in summary(result).items()
            if k not in ("success", "violations", "clean")
        }
        finish(tracer, "success" if result.success else "failure", stats)
    if output is not None or animate is not None:
        from pugu.execution.picture import draw_execution

        before = present([output, animate])
        draw_execution(problem, result, output, animate)
        for path, kind in ((output, "picture"), (animate, "animation")):
            if path is not None:
                say_wrote(path, kind, path in before)
    if as_json:
        emit_json(
            {"scenario": problem.name, "world": chosen.name, **summary(result)},
            problem,
        )
    else:
        click.echo(
            f"{problem.name}: {'success' if result.success else 'failure'} in "
            f"{result.cycles} cycles, {result.collisions} collisions, "
            f"{result.replans} replans"
        )
        if not result.success:
            click.echo(f"why: {why_failed(result, cycle_limit)}", err=True)
    return 0 if result.success else 1


def why_failed(result: Execution, cycle_limit: int) -> str:
    """Why a run did not succeed, in a sentence (its `ending`, the last divergence)."""
    reasons = {
        CYCLE_LIMIT: f"the goals did not hold within --cycle-limit {cycle_limit}",
        REPLAN_LIMIT: "the world diverged from the plan once more after the last "
        "allowed replan",
        NO_PLAN: "planning from what the agent perceived found no plan",
    }
    text = reasons.get(result.ending, result.ending)
    if result.divergences:
        cycle, last = result.divergences[-1]
        entity = f" of {last.entity}" if last.entity else ""
        text += f" (last divergence at cycle {cycle}: {last.reason}{entity})"
    return text


def summary(result: Execution) -> dict[str, Any]:
    """The figures of one execution, as JSON values."""
    return {
        "success": result.success,
        "collisions": result.collisions,
        "cycles": result.cycles,
        "replans": result.replans,
        "violations": result.violations,
        "clean": result.clean,
        **({} if result.success else {"ending": result.ending}),
    }
