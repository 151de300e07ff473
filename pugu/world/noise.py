"""Actuation and perception noise: ``act=0.02,dist=0.01,angle=0.5`` or a scale.

`act` is the relative standard deviation of each executed control value
(0.02: 2%), `dist` the standard deviation of a perceived distance in units
and `angle` that of a perceived angle in degrees; all are Gaussian. A single
number scales the `DEFAULT` profile (``1`` is that profile).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from pugu.errors import PugError


@dataclass(frozen=True, slots=True)
class Noise:
    """Standard deviations of actuation (relative) and perception noise."""

    act: float = 0.0
    dist: float = 0.0
    angle: float = 0.0

    def scaled(self, factor: float) -> Noise:
        """This profile with every deviation multiplied by `factor`."""
        return Noise(self.act * factor, self.dist * factor, self.angle * factor)


NONE = Noise()
DEFAULT = Noise(act=0.02, dist=0.01, angle=0.5)
"""The documented default profile: 2% actuation, 0.01 units, 0.5 degrees."""


def parse_noise(text: str | None) -> Noise:
    """The profile a ``--noise`` value names; PugError on a bad one."""
    if text is None or not text.strip():
        return NONE
    try:
        return DEFAULT.scaled(float(text))
    except ValueError:
        pass
    noise = NONE
    for part in text.split(","):
        name, sep, value = part.partition("=")
        name = name.strip()
        if not sep or name not in ("act", "dist", "angle"):
            raise PugError(f"bad noise {part!r}: expected act=, dist= or angle=")
        try:
            number = float(value)
        except ValueError:
            raise PugError(f"bad noise value {value!r} for {name}") from None
        if number < 0:
            raise PugError(f"noise {name} must not be negative")
        noise = replace(noise, **{name: number})
    return noise
