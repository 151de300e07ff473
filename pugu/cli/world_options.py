"""The options of ``pugu run`` and ``pugu evaluate`` that choose a world.

``--world auto|builtin|knowledge|irsim`` (auto: the built-in world for
rover-like scenarios, the knowledge world otherwise), ``--world-file PATH``
(the knowledge world's dynamics: docs/execution.md) and ``--noise SPEC``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click

from pugu.errors import PugError
from pugu.execution.worlds import WORLDS, chosen_world
from pugu.kb.load import Problem
from pugu.settings import parse_assignment
from pugu.world.noise import Noise, parse_noise
from pugu.world.profile import Profile, profile_for
from pugu.world.world_file import load_world


def world_option(function: Any) -> Any:
    """``--world NAME``: the world to execute in."""
    return click.option(
        "--world",
        type=click.Choice(WORLDS),
        default="auto",
        show_default=True,
        help="The world to execute in: auto is builtin for rover-like scenarios, "
        "knowledge (the domain's own processes) otherwise.",
    )(function)


def world_file_option(function: Any) -> Any:
    """``--world-file PATH``: the knowledge world's own knowledge."""
    return click.option(
        "--world-file",
        type=click.Path(path_type=Path),
        help="A knowledge (or problem) file whose processes are the knowledge "
        "world's true dynamics, instead of the agent's.",
    )(function)


def noise_option(function: Any) -> Any:
    """``--noise SPEC``: actuation and perception noise."""
    return click.option(
        "--noise",
        metavar="SPEC",
        help="act=0.02,dist=0.01,angle=0.5, or a number scaling that profile "
        "(or, in the knowledge world, the scenario's :noise).",
    )(function)


@dataclass(frozen=True, slots=True)
class WorldChoice:
    """A world's name (resolved), its dynamics and its noise."""

    name: str
    noise: Noise
    profile: Profile
    dynamics: Problem | None = None


def choose(
    problem: Problem,
    world: str,
    world_file: Path | None,
    noise: str | None,
    sets: Sequence[str],
) -> WorldChoice:
    """The world the options name for `problem`; PugError on a bad choice."""
    if world_file is not None and world == "auto":
        world = "knowledge"
    name = chosen_world(problem, world)
    if world_file is not None and name != "knowledge":
        raise PugError(
            f"--world-file gives the knowledge world its dynamics: expected "
            f"--world knowledge or auto, not {world}"
        )
    parsed = parse_noise(noise)
    profile = profile_for(problem, parsed, noise)
    dynamics = None
    if world_file is not None:
        overrides = [parse_assignment(text) for text in sets]
        dynamics = load_world(problem, world_file, overrides)
    return WorldChoice(name, parsed, profile, dynamics)
