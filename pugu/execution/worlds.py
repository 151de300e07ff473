"""The worlds execution can run in, by name, and one seeded run in them.

``builtin`` needs nothing more; ``irsim`` needs the ``sim`` extra
(``pip install 'pugu[sim]'``) and is imported only when it is asked for.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from pugu.errors import PugError
from pugu.execution.execute import Execution, Options, execute
from pugu.kb.load import Problem
from pugu.trace.tracer import Tracer
from pugu.world.builtin import BuiltinWorld
from pugu.world.noise import NONE, Noise
from pugu.world.surprise import Surprise

WORLDS = ("builtin", "irsim")
"""The names ``--world`` accepts."""


def run_in_world(
    problem: Problem,
    world: str = "builtin",
    *,
    noise: Noise = NONE,
    seed: int = 0,
    surprises: Sequence[Surprise] = (),
    options: Options | None = None,
    tracer: Tracer | None = None,
) -> Execution:
    """One execution of `problem` in the world named `world`.

    With ``plan-samples`` set, its planning samples futures seeded by
    ``plan-seed`` plus `seed`, and (unless a ``plan-*-noise`` setting is
    given) with the world's noise: the agent plans for the noise it meets.
    """
    problem = planning_for(problem, noise, seed)
    if world == "builtin":
        environment = BuiltinWorld(problem, noise=noise, seed=seed, surprises=surprises)
        return execute(problem, environment, options or Options(), tracer)
    if world == "irsim":
        from pugu.world.irsim import IrsimWorld

        with IrsimWorld(problem, noise=noise, seed=seed, surprises=surprises) as sim:
            return execute(problem, sim, options or Options(), tracer)
    raise PugError(f"unknown world {world!r}: expected one of {', '.join(WORLDS)}")


def planning_for(problem: Problem, noise: Noise, seed: int) -> Problem:
    """`problem` whose sampled planning knows the run's seed and noise."""
    settings = problem.settings
    if not settings.plan_samples:
        return problem
    changes: dict[str, float | int] = {"plan_seed": (settings.plan_seed + seed) % 2**53}
    given = (
        settings.plan_act_noise,
        settings.plan_dist_noise,
        settings.plan_angle_noise,
    )
    if not any(given):
        changes.update(
            plan_act_noise=noise.act,
            plan_dist_noise=noise.dist,
            plan_angle_noise=noise.angle,
        )
    return replace(problem, settings=replace(settings, **changes))  # type: ignore[arg-type]
