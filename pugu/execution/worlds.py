"""The worlds execution can run in, by name, and one seeded run in them.

``builtin`` needs nothing more; ``irsim`` needs the ``sim`` extra
(``pip install 'pugu[sim]'``) and is imported only when it is asked for;
``knowledge`` runs the domain's own processes (or a world file's,
`pugu.execution.world_file`). ``auto`` is the built-in world for rover-like
scenarios (`rover_like`) and the knowledge world for any other. A world that
cannot run a scenario says why, and what would make it run (`unfit`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from pugu.errors import PugError
from pugu.execution.attributes import AttributeMonitor
from pugu.execution.execute import Execution, Options, execute
from pugu.kb.load import Problem
from pugu.trace.tracer import Tracer
from pugu.world.builtin import BuiltinWorld
from pugu.world.knowledge import KnowledgeWorld
from pugu.world.noise import NONE, Noise
from pugu.world.profile import Profile, profile_for
from pugu.world.surprise import Surprise
from pugu.world.surprise_check import check_world_surprises

WORLDS = ("auto", "builtin", "knowledge", "irsim")
"""The names ``--world`` accepts."""

PLANAR = ("builtin", "irsim")
"""The worlds of a differential-drive robot among circles."""


def rover_reason(problem: Problem) -> str | None:
    """Why `problem` is not rover-like, or None when it is.

    Rover-like: a ``robot`` entity, a ``^move-rate`` or ``^turn-rate`` control
    of robots, and every other entity placed by ``^distance`` and ``^angle``.
    """
    robots = [p for p in problem.percepts if p.kind == "robot"]
    if not robots:
        return "the scenario has no entity of type robot"
    controls = {(c.kind, c.attr) for c in problem.controls}
    if not controls & {("robot", "move-rate"), ("robot", "turn-rate")}:
        return "its robots have no ^move-rate or ^turn-rate control"
    for percept in problem.percepts:
        names = {a for a, _ in percept.attrs}
        if percept.kind != "robot" and not {"distance", "angle"} <= names:
            return f"{percept.kind} {percept.ident} has no ^distance and ^angle"
    return None


def rover_like(problem: Problem) -> bool:
    """Whether the built-in world fits `problem` (see `rover_reason`)."""
    return rover_reason(problem) is None


def chosen_world(problem: Problem, world: str) -> str:
    """The world `world` names for `problem`: ``auto`` resolved."""
    if world == "auto":
        return "builtin" if rover_like(problem) else "knowledge"
    return world


def unfit(world: str, problem: Problem, dynamics: Problem | None = None) -> str | None:
    """Why `world` cannot run `problem`, and what would; None when it can."""
    if world in PLANAR:
        reason = rover_reason(problem)
        if reason is None:
            return None
        return (
            f"the {world} world cannot run scenario {problem.name}: it drives a "
            "robot by ^move-rate and ^turn-rate among entities placed by "
            f"^distance and ^angle, and {reason}: expected --world knowledge (or "
            "auto), which runs the domain's own processes"
        )
    if world == "knowledge" and not (dynamics or problem).kb.processes:
        return (
            f"the knowledge world cannot run scenario {problem.name}: it applies "
            "the knowledge's processes each cycle, and there are none: expected "
            "a (processes ...) section, or a world file with processes "
            "(--world-file)"
        )
    if world not in WORLDS:
        return f"unknown world {world!r}: expected one of {', '.join(WORLDS)}"
    return None


def run_in_world(
    problem: Problem,
    world: str = "auto",
    *,
    noise: Noise = NONE,
    seed: int = 0,
    surprises: Sequence[Surprise] = (),
    options: Options | None = None,
    tracer: Tracer | None = None,
    dynamics: Problem | None = None,
    profile: Profile | None = None,
) -> Execution:
    """One execution of `problem` in the world named `world`.

    Args:
        problem: The agent's scenario and knowledge.
        world: ``builtin``, ``irsim``, ``knowledge`` or ``auto``.
        noise: The rover's profile (``--noise``); in the knowledge world it
            gives `profile` when that is None (`pugu.world.profile.profile_for`).
        seed: The noise's seed.
        surprises: Changes at a cycle, checked against the scenario first.
        options: Execution limits.
        tracer: Where the run's events go.
        dynamics: The knowledge world's true dynamics (a world file's
            problem); by default `problem`.
        profile: The knowledge world's per-attribute noise.

    With ``plan-samples`` set, its planning samples futures seeded by
    ``plan-seed`` plus `seed`, and (unless a ``plan-*-noise`` setting is
    given) with the rover's noise model (`noise`): in the built-in and
    ir-sim worlds, the noise it meets; a scenario's per-attribute `profile`
    of the knowledge world is not handed to planning yet.

    Raises:
        PugError: When the world cannot run the scenario or a surprise.
    """
    problem = planning_for(problem, noise, seed)
    name = chosen_world(problem, world)
    reason = unfit(name, problem, dynamics)
    if reason is not None:
        raise PugError(reason)
    check_world_surprises(name, problem, surprises)
    options = options or Options()
    if name == "builtin":
        environment = BuiltinWorld(problem, noise=noise, seed=seed, surprises=surprises)
        return execute(problem, environment, options, tracer)
    if name == "knowledge":
        profile = profile if profile is not None else profile_for(problem, noise)
        truth = KnowledgeWorld(problem, dynamics, profile, seed, surprises)
        if options.compare is None:
            options = replace(options, compare=AttributeMonitor.of(problem, profile))
        return execute(problem, truth, options, tracer)
    from pugu.world.irsim import IrsimWorld

    with IrsimWorld(problem, noise=noise, seed=seed, surprises=surprises) as sim:
        return execute(problem, sim, options, tracer)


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
