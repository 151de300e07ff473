"""The environment interface (issue 8): what execution needs from a world.

Each cycle a world gives percepts -- typed entities with attributes,
egocentric as in the paper (``^distance`` and ``^angle`` from the robot,
angle + to the left) -- and takes values for the control attributes. It
counts collisions and reports its true, noise-free state for evaluation.
Any robot or simulator can be connected by an adapter with these methods
(see docs/execution.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Protocol

from pugu.mind.state import Percepts
from pugu.processing import EntityAttr


@dataclass(frozen=True, slots=True)
class Place:
    """An entity's true position in the world frame (x ahead at the start, y left)."""

    ident: str
    x: float
    y: float
    radius: float


@dataclass(frozen=True, slots=True)
class Truth:
    """The world's true state: the robot's pose and every entity's place."""

    x: float
    y: float
    heading: float
    places: tuple[Place, ...]


class Environment(Protocol):
    """A world an agent perceives and acts in, one cycle at a time."""

    def percepts(self) -> Percepts:
        """What the agent perceives now (possibly noisy)."""
        ...

    def act(self, controls: Mapping[EntityAttr, float]) -> None:
        """Apply one cycle of control values (already capped) and advance."""
        ...

    @property
    def collisions(self) -> int:
        """The number of contact episodes with obstacles so far."""
        ...

    def truth(self) -> Truth:
        """The true state, for evaluation and pictures."""
        ...
