"""The knowledge world and the surprise grammar (issue 18)."""

from __future__ import annotations

import pytest

import pugu
from pugu.errors import PugError
from pugu.world.knowledge import KnowledgeWorld
from pugu.world.profile import Profile, declared_profile
from pugu.world.surprise import Surprise, parse_surprise
from pugu.world.surprise_check import check_surprises, check_world_surprises

V1 = ("robot", "V1")


def attr(world: KnowledgeWorld, ident: str, name: str) -> object:
    percept = next(p for p in world.true_state().items if p.ident == ident)
    return percept.attr(name)


def test_the_processes_move_the_true_state_with_the_controls_sent() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    world = KnowledgeWorld(problem)
    world.act({("robot", "V1", "speed"): 0.3})
    assert attr(world, "V1", "x") == pytest.approx(0.3)
    assert attr(world, "V1", "battery") == pytest.approx(0.55 - 0.04 * 0.3)
    assert attr(world, "V1", "speed") == 0.3  # perceived as sent
    world.act({("robot", "V1", "speed"): 0.3, ("dock", "D1", "charge-rate"): 0.0})
    assert attr(world, "V1", "x") == pytest.approx(0.6)
    world.act({})
    assert attr(world, "V1", "speed") == 0.0  # nothing sent: 0, as in simulation
    assert world.percepts() == world.true_state()  # no perception noise
    assert world.collisions == 0
    assert world.truth().x == pytest.approx(0.6)
    assert {p.ident for p in world.truth().places} == {"D1", "C1", "C2"}


def test_noise_is_seeded_and_only_on_the_declared_attributes() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    profile = declared_profile(problem)

    def seen(seed: int) -> tuple[object, ...]:
        world = KnowledgeWorld(problem, profile=profile, seed=seed)
        world.act({("robot", "V1", "speed"): 0.3})
        robot = world.percepts().get(*V1)
        assert robot is not None
        return robot.attr("x"), robot.attr("battery"), attr(world, "V1", "x")

    first, again, other = seen(1), seen(1), seen(2)
    assert first == again and first != other
    assert first[2] != pytest.approx(0.3, abs=1e-12)  # actuation noise on ^speed
    assert first[0] != first[2]  # perception noise on ^x
    world = KnowledgeWorld(problem, profile=profile, seed=1)
    dock = world.percepts().get("dock", "D1")
    assert dock is not None and dock.attr("x") == 0.0  # no noise declared on it


def test_set_move_and_remove_surprises_change_the_true_state() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    changes = [
        parse_surprise("set:C1:dirt=0.25@1"),
        parse_surprise("move:C2:-2.5,0@2"),
        parse_surprise("remove:D1@2"),
        parse_surprise("set:C2:surface=tile@2"),
    ]
    world = KnowledgeWorld(problem, profile=Profile(), surprises=changes)
    world.act({})
    assert attr(world, "C1", "dirt") == 0.25
    world.act({})
    assert attr(world, "C2", "x") == -2.5
    assert attr(world, "C2", "surface") == "tile"
    assert world.true_state().get("dock", "D1") is None


def test_the_surprise_grammar() -> None:
    assert parse_surprise("set:C1:dirt=0.5@10") == Surprise(
        "set", "C1", 0.0, 0.0, None, 10, "dirt", 0.5
    )
    assert parse_surprise("set:C1:^surface=carpet@1").value == "carpet"
    assert parse_surprise("remove:O1@12") == Surprise(
        "remove", "O1", 0.0, 0.0, None, 12
    )
    for text in ("add:O9:4,0.1,0.3@40", "move:O2:5,0@25", "remove:O1@3"):
        assert parse_surprise(text).text() == text
    bad = ("set:C1:dirt@1", "set:C1:dirt=1x@1", "set:C1:=1@1", "remove:@1")
    for text in (*bad, "remove:O1:1@2", "set:C1:dirt=1@-1", "drop:O1@1"):
        with pytest.raises(PugError):
            parse_surprise(text)


def test_surprises_are_checked_against_the_scenario() -> None:
    rover = pugu.load_scenario("rover/obstacles")
    with pytest.raises(PugError, match=r"names O9.*did you mean O\d\?"):
        check_surprises(rover, [parse_surprise("move:O9:1,1@5")])
    with pytest.raises(PugError, match=r"has no \^radus.*did you mean \^radius\?"):
        check_surprises(rover, [parse_surprise("set:O2:radus=1@3")])
    # An entity added earlier can be moved; one removed earlier cannot.
    check_surprises(
        rover, [parse_surprise("move:O9:1,1@5"), parse_surprise("add:O9:1,1,0.2@2")]
    )
    with pytest.raises(PugError, match="not in scenario obstacles at cycle 5"):
        check_surprises(
            rover, [parse_surprise("remove:O1@2"), parse_surprise("move:O1:1,1@5")]
        )
    vacuum = pugu.load_scenario("vacuum/recharge")
    with pytest.raises(PugError, match="does not make new entities"):
        check_world_surprises("knowledge", vacuum, [parse_surprise("add:O9:1,1,1@2")])
    with pytest.raises(PugError, match="add and move surprises only"):
        check_world_surprises("irsim", rover, [parse_surprise("remove:O1@2")])
    with pytest.raises(PugError, match="cannot remove its robot"):
        check_world_surprises("builtin", rover, [parse_surprise("remove:R1@2")])
    check_world_surprises("knowledge", vacuum, [parse_surprise("set:V1:speed=0.1@2")])
    with pytest.raises(PugError, match="expected a number"):
        check_surprises(vacuum, [parse_surprise("set:C1:dirt=inf@2")])
    with pytest.raises(PugError, match="expected a symbol"):
        check_surprises(vacuum, [parse_surprise("set:C1:surface=2@2")])
