"""Seeded scene generators: cluttered obstacle fields and padded scenes (issue 17).

Both write a problem file (the shipped rover knowledge, by its absolute
path) and are the same for the same arguments:

* `cluttered`: `count` obstacles of radius 0.4 scattered uniformly in x in
  [1, 12] and y in [-5, 5] (x ahead of the rover, y to its left) around its
  way to a target site at (7.5, 0), centres at least 0.85 apart, none
  within 0.8 of the start or 1.0 of the target; drawn by rejection, so a
  seed that cannot place them all within `MAX_TRIES` draws is an error.
* `padded`: a shipped rover scenario plus `count` far objects of type
  ``rock`` (which no skill, motive or goal names), 15 to 40 units away at
  any bearing, radius 0.4.

Positions are egocentric as the rover sees them (distance and angle in
degrees from its heading), rounded to 1e-6.
"""

from __future__ import annotations

import math
import random
import re
from pathlib import Path

from pugu.domains import DOMAINS_DIR, resolve

ROVER = DOMAINS_DIR / "rover" / "rover.pug"
TARGET = (7.5, 0.0)
RADIUS = 0.4
MAX_TRIES = 200_000
"""Rejection draws at most, for one field."""


def _percept(ident: str, kind: str, x: float, y: float) -> str:
    distance, angle = math.hypot(x, y), math.degrees(math.atan2(y, x))
    return (
        f"(object ^id {ident} ^type {kind} ^distance {distance:.6f} "
        f"^angle {angle:.6f} ^radius {RADIUS})"
    )


def field_positions(count: int, seed: int) -> list[tuple[float, float]]:
    """The obstacles' ``(x, y)`` centres of the field `count`, `seed`."""
    rng = random.Random(seed)
    placed: list[tuple[float, float]] = []
    for _ in range(MAX_TRIES):
        if len(placed) == count:
            return placed
        x, y = rng.uniform(1.0, 12.0), rng.uniform(-5.0, 5.0)
        if math.hypot(x, y) < 0.8 or math.dist((x, y), TARGET) < 1.0:
            continue
        if all(math.dist((x, y), other) >= 0.85 for other in placed):
            placed.append((x, y))
    if len(placed) == count:
        return placed
    raise ValueError(f"could not place {count} obstacles with seed {seed}")


def cluttered(count: int, seed: int) -> str:
    """A cluttered field's problem text: reach the target past `count` obstacles."""
    obstacles = [
        _percept(f"B{index + 1}", "obstacle", x, y)
        for index, (x, y) in enumerate(field_positions(count, seed))
    ]
    target = _percept("T1", "target", *TARGET)
    return (
        f"(scenario field-{count}-{seed}\n"
        f'  :knowledge ("{ROVER}")\n'
        "  :percepts ((robot ^id R1 ^radius 0.15)\n"
        + "".join(f"             {line}\n" for line in [*obstacles, target])
        + "  )\n"
        "  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0))\n"
        "             (sensor ^grip-rate (-1.0 1.0)))\n"
        "  :goals ((robot-at ^id (R1 T1))))\n"
    )


def padded(scenario: str, count: int, seed: int) -> str:
    """The problem text of the shipped `scenario` with `count` far rocks added."""
    text = Path(resolve(f"rover/{scenario}")).read_text(encoding="utf-8")
    text = re.sub(r':knowledge \("[^"]*"\)', f':knowledge ("{ROVER}")', text)
    rng = random.Random(seed * 1_000_003 + count)
    rocks = []
    for index in range(count):
        distance = rng.uniform(15.0, 40.0)
        angle = math.radians(rng.uniform(-180.0, 180.0))
        x, y = distance * math.cos(angle), distance * math.sin(angle)
        rocks.append(_percept(f"P{index + 1}", "rock", x, y))
    added = "".join(f"\n             {line}" for line in rocks)
    return text.replace(
        ":percepts (", ":percepts (" + added.lstrip() + "\n             ", 1
    )


def write(text: str, folder: Path, name: str) -> Path:
    """`text` as the problem file ``folder/NAME.pug``."""
    path = folder / f"{name}.pug"
    path.write_text(text, encoding="utf-8")
    return path
