"""The rover's simulation by hand, keeping only what a planner keeps.

What `pugu.simulation.simulate` returns, computed as `benchmarks.by_hand_tuned`
computes it (the same floating-point operations in the same order) but with
no record per step: the number of states, why the run ended, the summed
utility, the negative events, the goals achieved, and the final state (its
entities and its beliefs). The beliefs of the states before the last one
are used and dropped; robot-facing, which nothing in a run reads, is
derived for the final state only.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence
from dataclasses import dataclass

from benchmarks.by_hand_skills import Intention, bind
from benchmarks.by_hand_tuned import (
    Key,
    Motives,
    predict,
    write_controls,
)
from benchmarks.by_hand_world import PREDICATES, SATISFIED, Frame, World, beliefs

NegativeEvent = tuple[int, str, Key, float]
"""``(step, motive, key, value)``, as `pugu.utility.UtilityEvent` holds it."""


@dataclass(frozen=True, slots=True)
class Summary:
    """A run's outcome: what `pugu.simulation.Simulation` keeps."""

    steps: int
    ending: str  # satisfied, step_limit or no_change, as `pugu.simulation.Ending`
    utility: float
    negative: tuple[NegativeEvent, ...]
    achieved: frozenset[Key]
    final: World
    beliefs: Frame  # the final state's


def simulate(
    world: World,
    intentions: Sequence[Intention],
    target: Key,
    goals: Collection[Key],
    achieved: Collection[Key] = (),
    step_limit: int = 500,
    negated: bool = False,
) -> Summary:
    """The summary of the trajectory from `world` (which it updates in place)."""
    skills = [bind(i, world) for i in intentions]
    motives = Motives(world, goals, set(achieved))
    position, pair = PREDICATES[target[0]], target[1]
    utility = 0.0
    negative: list[NegativeEvent] = []
    index = 0
    while True:
        f = beliefs(world, facings=False)
        for motive, key, value in motives.score(f):
            utility += value
            if value < 0.0:
                negative.append((index, motive, key, value))
        belief = f[position].get(pair)
        v = 0.0 if belief is None else belief[0]
        if (1.0 - v if negated else v) >= SATISFIED:
            ending = "satisfied"
            break
        if index + 1 >= step_limit:
            ending = "step_limit"
            break
        for skill in skills:
            skill(f)
        write_controls(world)
        if not predict(world):
            ending = "no_change"
            break
        index += 1
    achieved_now = frozenset(motives.achieved)
    final = beliefs(world)  # the final state's beliefs in full
    return Summary(
        index + 1, ending, utility, tuple(negative), achieved_now, world, final
    )
