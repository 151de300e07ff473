"""Seeded rover scenes of any size: one robot, a handful of sensors, many objects.

Objects alternate between targets and obstacles, at distances up to 12 and
bearings all round, so that every rover concept has work: obstacles close
ahead are approaching, sensors lie near some targets (sensor-at), and the
number of sensors stays fixed so that sensor-by-target beliefs grow linearly
with the objects.
"""

from __future__ import annotations

import random

from pugu.domains import resolve
from pugu.kb.load import Problem, load_problem
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts

SENSORS = 3
"""Sensors in every scene."""


def rover_problem() -> Problem:
    """The rover knowledge base (as loaded with the navigation scenario)."""
    return load_problem(resolve("rover/navigation"))


def scene(objects: int, seed: int = 7) -> Percepts:
    """A scene with `objects` objects and `SENSORS` sensors, the same for a seed."""
    rng = random.Random(seed * 1_000_003 + objects)
    made = [
        Percept.make(
            "robot", "R1", {"radius": 0.15, "move-rate": 0.0, "turn-rate": 0.0}
        )
    ]
    for index in range(objects):
        made.append(
            Percept.make(
                "object",
                f"O{index + 1}",
                {
                    "type": "target" if index % 2 == 0 else "obstacle",
                    "distance": round(rng.uniform(0.3, 12.0), 6),
                    "angle": round(rng.uniform(-180.0, 180.0), 6),
                    "radius": round(rng.uniform(0.1, 0.6), 6),
                },
            )
        )
    for index in range(SENSORS):
        made.append(
            Percept.make(
                "sensor",
                f"S{index + 1}",
                {
                    "distance": round(rng.uniform(0.0, 8.0), 6),
                    "angle": round(rng.uniform(-180.0, 180.0), 6),
                    "radius": 0.05,
                    "held": float(index == 0),
                    "grip-rate": 0.0,
                },
            )
        )
    return Percepts.of(made)
