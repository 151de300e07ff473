"""Execution in a world: perceive, infer, act, monitor and replan."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import pytest
from helpers import straight_scenario

import pugu
from pugu.execution.execute import execute
from pugu.execution.monitoring import divergence
from pugu.execution.worlds import run_in_world
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.processing import EntityAttr
from pugu.trace.tracer import ListTracer
from pugu.world.builtin import BuiltinWorld
from pugu.world.environment import Truth
from pugu.world.noise import DEFAULT
from pugu.world.surprise import parse_surprise

SCENARIOS = ("navigation", "obstacles", "delivery", "selection")


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_paper_scenario_succeeds_without_noise(name: str) -> None:
    result = run_in_world(pugu.load_scenario(f"rover/{name}"))
    assert result.success
    assert result.collisions == 0
    assert result.replans == 0


def test_the_executed_path_passes_the_obstacles_on_the_planned_sides() -> None:
    result = run_in_world(pugu.load_scenario("rover/obstacles", avoid_margin=0.2))
    assert result.success and result.collisions == 0
    # (avoid-on-left R1 O1): the robot passes O1 at (2, -0.25) on its left,
    # (avoid-on-right R1 O2): and O2 at (4.5, 0.45) on its right.
    assert _y_at(result.path, 2.0) > -0.25 + 0.55
    assert _y_at(result.path, 4.5) < 0.45 - 0.55


def _y_at(path: tuple[Truth, ...], x: float) -> float:
    return min(path, key=lambda t: abs(t.x - x)).y


@pytest.mark.parametrize("name", SCENARIOS)
def test_noisy_runs_succeed_without_collisions(name: str) -> None:
    problem = pugu.load_scenario(f"rover/{name}", avoid_margin=0.2)
    for seed in range(3):
        result = run_in_world(problem, noise=DEFAULT, seed=seed)
        assert result.success and result.collisions == 0, seed


def test_an_obstacle_appearing_across_the_path_is_avoided_by_replanning(
    tmp_path: Path,
) -> None:
    problem = pugu.load_scenario(straight_scenario(tmp_path), avoid_margin=0.2)
    surprise = parse_surprise("add:O9:4.0,0.1,0.4@3")
    blind = run_in_world(problem, options=None)
    assert blind.success and blind.replans == 0
    tracer = ListTracer()
    result = run_in_world(problem, surprises=(surprise,), tracer=tracer)
    assert result.success
    assert result.collisions == 0
    assert result.replans == 1
    kinds = [e.kind for e in tracer.events]
    assert "divergence" in kinds and "replan" in kinds and "executed" in kinds
    assert result.divergences[0][1].reason == "new entity"
    assert _y_at(result.path, 4.0) < 0.1 - 0.55  # avoided on the right


class Dropping:
    """An adapter around the built-in world whose robot drops S1 at a cycle."""

    def __init__(self, world: BuiltinWorld, cycle: int) -> None:
        self.world = world
        self.cycle = cycle

    def percepts(self) -> Percepts:
        return self.world.percepts()

    def act(self, controls: Mapping[EntityAttr, float]) -> None:
        self.world.act(controls)
        if self.world.cycle == self.cycle:
            self.world.act({("sensor", "S1", "grip-rate"): -1.0})

    @property
    def collisions(self) -> int:
        return self.world.collisions

    def truth(self) -> Truth:
        return self.world.truth()


def test_a_dropped_sensor_makes_the_agent_replan_and_pick_it_up() -> None:
    problem = pugu.load_scenario("rover/delivery")
    result = execute(problem, Dropping(BuiltinWorld(problem), 50))
    assert result.success
    assert result.replans >= 1
    assert result.divergences[0][1].reason == "held changed"


def test_divergence_is_zero_for_the_same_percepts_and_flags_new_entities() -> None:
    a = Percept.make("object", "O1", {"distance": 2.0, "angle": 0.0})
    b = Percept.make("object", "O2", {"distance": 1.0, "angle": 90.0})
    assert divergence(Percepts.of([a]), Percepts.of([a])).amount == 0.0
    moved = Percept.make("object", "O1", {"distance": 2.0, "angle": 90.0})
    assert divergence(Percepts.of([moved]), Percepts.of([a])).amount > 2.0
    assert divergence(Percepts.of([a, b]), Percepts.of([a])).reason == "new entity"
