"""Noise on numbers: the rules the worlds and sampled planning share.

A control as executed (`actuated`: scaled by ``1 + N(0, deviation)``, with
no number drawn when there is no noise or the value is 0) and an angle in
degrees brought into (-180, 180] (`wrapped`). The built-in and knowledge
worlds (`pugu.world`) execute with them, and a sampled future
(`pugu.sampling`) imagines execution with them, so what planning expects
and what a world does are one rule.
"""

from __future__ import annotations

import math
from typing import Protocol


class Gaussian(Protocol):
    """What draws a normal deviate (`random.Random` does)."""

    def gauss(self, mu: float = ..., sigma: float = ...) -> float:
        """A deviate of mean `mu` and standard deviation `sigma`."""
        ...


def actuated(value: float, deviation: float, rng: Gaussian) -> float:
    """`value` as executed: scaled by ``1 + N(0, deviation)`` (relative noise)."""
    if deviation == 0.0 or value == 0.0:
        return value
    return value * (1.0 + rng.gauss(0.0, deviation))


def wrapped(angle: float) -> float:
    """An angle brought into (-180, 180]."""
    if -180.0 < angle <= 180.0:
        return angle
    return angle - 360.0 * math.floor((angle + 180.0) / 360.0)
