"""``pugu evaluate SCENARIO...``: seeded executions, summarised per scenario."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import click

from pugu.cli.options import emit_json, json_option, load, set_option
from pugu.cli.run import cycle_limit_option, noise_option, world_option
from pugu.execution.execute import Execution, Options
from pugu.execution.worlds import run_in_world
from pugu.kb.load import Problem
from pugu.world.noise import Noise, parse_noise


@dataclass(frozen=True, slots=True)
class Evaluation:
    """The figures of N seeded executions of one scenario."""

    scenario: str
    runs: int
    success_rate: float
    collisions: int
    mean_cycles: float
    mean_replans: float


def evaluate(
    problem: Problem,
    world: str,
    runs: int,
    noise: Noise,
    options: Options | None = None,
    first_seed: int = 0,
) -> Evaluation:
    """`runs` executions of `problem` with seeds `first_seed`, `first_seed + 1`, ..."""
    results: list[Execution] = [
        run_in_world(
            problem, world, noise=noise, seed=seed, options=options or Options()
        )
        for seed in range(first_seed, first_seed + runs)
    ]
    return Evaluation(
        scenario=problem.name,
        runs=runs,
        success_rate=sum(r.success for r in results) / runs,
        collisions=sum(r.collisions for r in results),
        mean_cycles=sum(r.cycles for r in results) / runs,
        mean_replans=sum(r.replans for r in results) / runs,
    )


@click.command("evaluate")
@click.argument("scenarios", nargs=-1, required=True)
@world_option
@click.option(
    "--runs", type=click.IntRange(1), default=10, show_default=True, help="Seeded runs."
)
@noise_option
@click.option("--seed", type=int, default=0, show_default=True, help="First seed.")
@cycle_limit_option
@set_option
@json_option
def evaluate_command(
    scenarios: tuple[str, ...],
    world: str,
    runs: int,
    noise: str | None,
    seed: int,
    cycle_limit: int,
    sets: tuple[str, ...],
    as_json: bool,
) -> int:
    """Execute each SCENARIO --runs times and print its success rate.

    Exit 0 when every run of every scenario succeeded; 1 otherwise.
    """
    profile = parse_noise(noise)
    options = Options(cycle_limit=cycle_limit)
    found = [
        evaluate(load(name, sets), world, runs, profile, options, seed)
        for name in scenarios
    ]
    if as_json:
        emit_json({"world": world, "results": [asdict(e) for e in found]})
    else:
        _print(found)
    perfect = all(e.success_rate == 1.0 for e in found)
    return 0 if perfect else 1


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
