"""Surprises: an obstacle added or moved at a cycle, in world coordinates.

``add:O9:x,y,r@40`` adds obstacle O9 of radius r at (x, y) at cycle 40;
``move:O2:x,y@25`` moves O2 to (x, y) at cycle 25. The world frame has the
robot's start at the origin, x ahead and y to the left.
"""

from __future__ import annotations

from dataclasses import dataclass

from pugu.errors import PugError


@dataclass(frozen=True, slots=True)
class Surprise:
    """One change to the world at a cycle; `radius` is None for a move."""

    action: str
    ident: str
    x: float
    y: float
    radius: float | None
    cycle: int


def parse_surprise(text: str) -> Surprise:
    """The surprise a ``--surprise`` value names; PugError on a bad one."""
    head, at, cycle = text.partition("@")
    parts = head.split(":")
    if not at or len(parts) != 3 or parts[0] not in ("add", "move"):
        raise PugError(
            f"bad surprise {text!r}: expected add:ID:x,y,r@N or move:ID:x,y@N"
        )
    action, ident, where = parts
    try:
        numbers = [float(n) for n in where.split(",")]
        when = int(cycle)
    except ValueError:
        raise PugError(f"bad number in surprise {text!r}") from None
    wanted = 3 if action == "add" else 2
    if len(numbers) != wanted or when < 0:
        raise PugError(f"bad surprise {text!r}: {action} takes {wanted} numbers")
    radius = numbers[2] if action == "add" else None
    return Surprise(action, ident, numbers[0], numbers[1], radius, when)
