"""The worlds execution can run in, by name, and one seeded run in them.

``builtin`` needs nothing more; ``irsim`` needs the ``sim`` extra
(``pip install 'pugu[sim]'``) and is imported only when it is asked for.
"""

from __future__ import annotations

from collections.abc import Sequence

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
    """One execution of `problem` in the world named `world`."""
    if world == "builtin":
        environment = BuiltinWorld(problem, noise=noise, seed=seed, surprises=surprises)
        return execute(problem, environment, options or Options(), tracer)
    if world == "irsim":
        from pugu.world.irsim import IrsimWorld

        with IrsimWorld(problem, noise=noise, seed=seed, surprises=surprises) as sim:
            return execute(problem, sim, options or Options(), tracer)
    raise PugError(f"unknown world {world!r}: expected one of {', '.join(WORLDS)}")
