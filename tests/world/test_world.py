"""The built-in world: kinematics, perception, grip, collisions, noise, surprises."""

from __future__ import annotations

import math

import pytest
from helpers import MOVE, TURN, number

import pugu
from pugu.errors import PugError
from pugu.world.builtin import BuiltinWorld
from pugu.world.environment import Environment
from pugu.world.noise import DEFAULT, Noise, parse_noise
from pugu.world.surprise import Surprise, parse_surprise


def test_the_builtin_world_is_an_environment() -> None:
    world: Environment = BuiltinWorld(pugu.load_scenario("rover/obstacles"))
    assert world.collisions == 0


def test_the_world_frame_starts_from_the_percepts() -> None:
    world = BuiltinWorld(pugu.load_scenario("rover/obstacles"))
    places = {p.ident: (p.x, p.y) for p in world.truth().places}
    assert places["O1"] == pytest.approx((2.0, -0.25))
    assert places["O3"] == pytest.approx((7.5, 0.0))
    assert number(world, "O1", "distance") == pytest.approx(2.0155644)


def test_a_cycle_translates_forward_then_rotates_left() -> None:
    world = BuiltinWorld(pugu.load_scenario("rover/obstacles"))
    world.act({MOVE: 0.5, TURN: 10.0})
    truth = world.truth()
    assert (truth.x, truth.y, truth.heading) == pytest.approx((0.5, 0.0, 10.0))
    assert number(world, "O3", "distance") == pytest.approx(7.0)
    assert number(world, "O3", "angle") == pytest.approx(-10.0)  # + is left


def test_a_collision_is_counted_once_per_contact_episode() -> None:
    world = BuiltinWorld(pugu.load_scenario("rover/obstacles"))
    for _ in range(3):
        world.act({MOVE: 0.5})  # (1.5, 0): just clear of O1 at (2, -0.25)
    assert world.collisions == 0
    world.act({MOVE: 0.25})  # (1.75, 0): in contact
    world.act({MOVE: 0.25})  # (2.0, 0): the same episode
    assert world.collisions == 1
    world.act({MOVE: 0.5})  # (2.5, 0): clear again
    world.act({MOVE: -0.5})  # back into contact: a second episode
    assert world.collisions == 2


def test_a_held_sensor_moves_with_the_robot_and_stays_where_released() -> None:
    world = BuiltinWorld(pugu.load_scenario("rover/delivery"))
    world.act({MOVE: 0.5})
    assert number(world, "S1", "distance") == 0.0
    world.act({("sensor", "S1", "grip-rate"): -1.0})
    assert number(world, "S1", "held") == 0.0
    world.act({MOVE: 0.5})
    assert number(world, "S1", "distance") == pytest.approx(0.5)
    world.act({("sensor", "S1", "grip-rate"): 1.0})
    assert number(world, "S1", "held") == 0.0  # out of reach: 0.5 > 0.15 + 0.25
    world.act({MOVE: -0.5})
    world.act({("sensor", "S1", "grip-rate"): 1.0})
    assert number(world, "S1", "held") == 1.0


def test_noise_is_seeded() -> None:
    problem = pugu.load_scenario("rover/obstacles")
    runs = []
    for seed in (1, 1, 2):
        world = BuiltinWorld(problem, noise=DEFAULT, seed=seed)
        world.act({MOVE: 0.5, TURN: 5.0})
        runs.append((world.truth(), world.percepts()))
    assert runs[0] == runs[1]
    assert runs[0] != runs[2]
    assert runs[0][0].x == pytest.approx(0.5, abs=0.05)


def test_noise_specs() -> None:
    assert parse_noise("act=0.02,dist=0.01,angle=0.5") == DEFAULT
    assert parse_noise("1") == DEFAULT
    assert parse_noise("2").angle == pytest.approx(1.0)
    assert parse_noise(None) == Noise()
    assert parse_noise("act=0.1") == Noise(act=0.1)
    for bad in ("speed=1", "act=x", "act=-1", "act"):
        with pytest.raises(PugError):
            parse_noise(bad)


def test_surprise_specs() -> None:
    assert parse_surprise("add:O9:4,0.1,0.3@40") == Surprise(
        "add", "O9", 4.0, 0.1, 0.3, 40
    )
    assert parse_surprise("move:O2:5,0@25") == Surprise(
        "move", "O2", 5.0, 0.0, None, 25
    )
    for bad in ("add:O9:4,0@40", "move:O2:5,0", "drop:O2:1,1@3", "add:O9:a,b,c@1"):
        with pytest.raises(PugError):
            parse_surprise(bad)


def test_surprises_happen_at_their_cycle() -> None:
    problem = pugu.load_scenario("rover/obstacles")
    changes = (parse_surprise("add:O9:3,1,0.2@2"), parse_surprise("move:O2:5,0@1"))
    world = BuiltinWorld(problem, surprises=changes)
    world.act({})
    places = {p.ident: p for p in world.truth().places}
    assert "O9" not in places
    assert (places["O2"].x, places["O2"].y) == (5.0, 0.0)
    world.act({})
    assert number(world, "O9", "distance") == pytest.approx(math.hypot(3, 1))
