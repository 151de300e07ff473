"""``pugu evaluate SCENARIO...``: seeded executions, summarised per scenario."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import click

from pugu.cli.exits import EXIT_RESOURCE
from pugu.cli.options import emit_json, json_option, load, quiet_option, set_option
from pugu.cli.run import cycle_limit_option
from pugu.cli.signals import CpuLimitExpired, rearm_cpu_limit
from pugu.cli.world_options import (
    choose,
    noise_option,
    world_file_option,
    world_option,
)
from pugu.execution.execute import Execution, Options
from pugu.execution.worlds import run_in_world
from pugu.kb.load import Problem
from pugu.world.noise import Noise
from pugu.world.profile import Profile


@dataclass(frozen=True, slots=True)
class Evaluation:
    """The figures of N seeded executions of one scenario.

    `stopped` says why the evaluation ended before its last run (a planning
    call past ``cpu-limit``); then `runs` counts the runs that finished.
    `violations` counts violation episodes over every run, and `clean` is
    the fraction of runs that succeeded with no violation and no collision.
    """

    scenario: str
    runs: int
    success_rate: float
    collisions: int
    mean_cycles: float
    mean_replans: float
    stopped: str | None = None
    violations: int = 0
    clean: float = 0.0
    world: str = ""  # the world the runs were in (``--world auto`` resolved)


def evaluate(
    problem: Problem,
    world: str,
    runs: int,
    noise: Noise,
    options: Options | None = None,
    first_seed: int = 0,
    *,
    dynamics: Problem | None = None,
    profile: Profile | None = None,
) -> Evaluation:
    """`runs` executions of `problem` with seeds `first_seed`, `first_seed + 1`, ...

    A run stopped by the CPU-time safety net ends the evaluation: the runs
    finished before it are summarised, with the reason in `stopped`.
    """
    results: list[Execution] = []
    stopped = None
    for seed in range(first_seed, first_seed + runs):
        try:
            results.append(
                run_in_world(
                    problem,
                    world,
                    noise=noise,
                    seed=seed,
                    options=options or Options(),
                    dynamics=dynamics,
                    profile=profile,
                )
            )
        except CpuLimitExpired as expired:
            stopped = (
                f"run {seed - first_seed + 1} (seed {seed}) was stopped: a planning "
                f"call reached the CPU-time limit of {expired.seconds:g} s "
                "(setting cpu-limit)"
            )
            break
    done = max(len(results), 1)  # no run finished: every figure is 0
    return Evaluation(
        scenario=problem.name,
        world=world,
        runs=len(results),
        success_rate=sum(r.success for r in results) / done,
        collisions=sum(r.collisions for r in results),
        mean_cycles=sum(r.cycles for r in results) / done,
        mean_replans=sum(r.replans for r in results) / done,
        stopped=stopped,
        violations=sum(r.violations for r in results),
        clean=sum(r.clean for r in results) / done,
    )


@click.command("evaluate")
@click.argument("scenarios", nargs=-1, required=True)
@world_option
@world_file_option
@click.option(
    "--runs", type=click.IntRange(1), default=10, show_default=True, help="Seeded runs."
)
@noise_option
@click.option("--seed", type=int, default=0, show_default=True, help="First seed.")
@cycle_limit_option
@set_option
@quiet_option
@json_option
def evaluate_command(
    scenarios: tuple[str, ...],
    world: str,
    world_file: Path | None,
    runs: int,
    noise: str | None,
    seed: int,
    cycle_limit: int,
    sets: tuple[str, ...],
    as_json: bool,
    quiet: bool,
) -> int:
    """Execute each SCENARIO --runs times and print its success rate.

    Exit 0 when every run of every scenario succeeded; 1 otherwise.
    """
    options = Options(cycle_limit=cycle_limit, before_planning=rearm_cpu_limit)
    found: list[Evaluation] = []
    names: list[str] = []
    for name in scenarios:  # each planning call has the whole cpu-limit
        problem = load(name, sets, quiet)
        chosen = choose(problem, world, world_file, noise, sets)
        names.append(chosen.name)
        found.append(
            evaluate(
                problem,
                chosen.name,
                runs,
                chosen.noise,
                options,
                seed,
                dynamics=chosen.dynamics,
                profile=chosen.profile,
            )
        )
        if found[-1].stopped:
            break
    if as_json:
        shown = names[0] if len(set(names)) == 1 else world
        emit_json({"world": shown, "results": [_json(e) for e in found]})
    else:
        _print(found)
    stopped = found[-1].stopped
    if stopped:
        click.echo(f"pugu: {found[-1].scenario}: {stopped}", err=True)
        return EXIT_RESOURCE
    perfect = all(e.success_rate == 1.0 for e in found)
    return 0 if perfect else 1


def _json(evaluation: Evaluation) -> dict[str, Any]:
    """An evaluation as JSON; ``stopped`` only when it was stopped."""
    data = asdict(evaluation)
    if data["stopped"] is None:
        del data["stopped"]
    return data


def _print(found: Sequence[Evaluation]) -> None:
    rows: list[tuple[Any, ...]] = [
        ("scenario", "runs", "success", "collisions", "mean cycles", "mean replans")
    ]
    for e in found:
        rows.append(
            (
                e.scenario,
                e.runs,
                f"{100 * e.success_rate:.0f}%",
                e.collisions,
                f"{e.mean_cycles:.1f}",
                f"{e.mean_replans:.2f}",
            )
        )
    widths = [max(len(str(row[i])) for row in rows) for i in range(len(rows[0]))]
    for row in rows:
        line = "  ".join(str(v).ljust(w) for v, w in zip(row, widths, strict=True))
        click.echo(line.rstrip())


__all__ = ["Evaluation", "evaluate", "evaluate_command"]
