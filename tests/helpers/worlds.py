"""Worlds and executions."""

from __future__ import annotations

from pathlib import Path

from pugu.domains import resolve
from pugu.world.environment import Environment

MOVE = ("robot", "R1", "move-rate")


TURN = ("robot", "R1", "turn-rate")


def number(world: Environment, ident: str, attr: str) -> float:
    """The float value of `attr` in the world's percept of `ident`."""
    for percept in world.percepts().items:
        if percept.ident == ident:
            value = percept.attr(attr)
            assert isinstance(value, float)
            return value
    raise AssertionError(ident)


def straight_scenario(folder: Path) -> Path:
    """A target 8 units straight ahead and nothing in the way."""
    rover = resolve("rover/rover")
    path = folder / "straight.pug"
    path.write_text(
        f'(scenario straight :knowledge ("{rover}")\n'
        "  :percepts ((robot ^id R1 ^radius 0.15)\n"
        "             (object ^id O1 ^type target ^distance 8.0 ^angle 0.0\n"
        "                     ^radius 0.4))\n"
        "  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))\n"
        "  :goals ((robot-at ^id (R1 O1))))\n"
    )
    return path


def drain_world(folder: Path, factor: float = 1.3) -> Path:
    """A world file: the vacuum domain with a battery draining `factor` faster."""
    vacuum = resolve("vacuum/vacuum")
    path = folder / "drain.pug"
    path.write_text(
        f'(scenario drain :knowledge ("{vacuum}")\n'
        f"  :settings ((drive-cost {0.04 * factor:.6f})"
        f" (suction-cost {0.01 * factor:.6f})))\n"
    )
    return path
