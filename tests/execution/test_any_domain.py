"""Execution of any domain in the knowledge world (issue 18).

The vacuum domain runs closed-loop on its own processes; monitoring
compares every attribute; a world file whose battery drains faster than the
agent's knowledge says is detected and replanned; violations are counted
on the true state.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import drain_world

import pugu
from pugu.errors import PugError
from pugu.execution.attributes import FLOOR, AttributeMonitor
from pugu.execution.execute import Options
from pugu.execution.worlds import chosen_world, run_in_world, unfit
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.trace.events import DivergenceFound
from pugu.trace.tracer import ListTracer
from pugu.world.noise import DEFAULT
from pugu.world.profile import Profile, declared_profile, profile_for
from pugu.world.surprise import parse_surprise
from pugu.world.world_file import load_world

VACUUM = ("vacuum/recharge", "vacuum/doorway")


@pytest.mark.parametrize("name", VACUUM)
def test_vacuum_scenarios_succeed_clean_without_noise(name: str) -> None:
    problem = pugu.load_scenario(name)
    assert chosen_world(problem, "auto") == "knowledge"
    result = run_in_world(problem, "auto")
    assert result.success and result.clean
    assert (result.violations, result.collisions, result.replans) == (0, 0, 0)
    assert len(result.states) == result.cycles + 1
    # The goals hold in the world's true state: every cell is clean.
    for cell in result.states[-1].of_kind("cell"):
        assert cell.attr("dirt") == pytest.approx(0.0, abs=0.011)


@pytest.mark.parametrize("name", VACUUM)
def test_vacuum_scenarios_succeed_with_noise(name: str) -> None:
    problem = pugu.load_scenario(name)
    results = [run_in_world(problem, noise=DEFAULT, seed=s) for s in range(20)]
    assert sum(r.success for r in results) >= 19
    assert any(r.replans for r in results)  # the noise is felt and replanned


def test_the_scenario_noise_profile_is_scaled() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    declared = declared_profile(problem)
    assert declared.perceive[("robot", "x")] == 0.01
    assert declared.act[("robot", "speed")] == 0.02
    doubled = profile_for(problem, DEFAULT.scaled(2.0), "2")
    assert doubled.perceive[("robot", "x")] == pytest.approx(0.02)
    named = profile_for(problem, DEFAULT, "act=0.02,dist=0.01,angle=0.5")
    assert named.perceive == {}  # no entity of the vacuum has ^distance
    assert named.act[("dock", "charge-rate")] == 0.02
    rover = pugu.load_scenario("rover/navigation")
    assert declared_profile(rover).perceive == {}  # no :noise: actuation only
    assert declared_profile(rover).act[("robot", "move-rate")] == DEFAULT.act


def test_a_battery_draining_faster_is_detected_and_replanned(tmp_path: Path) -> None:
    problem = pugu.load_scenario("vacuum/doorway")
    world = load_world(problem, drain_world(tmp_path, 1.3))
    assert world.settings.parameters["drive-cost"] == pytest.approx(0.052)
    assert problem.settings.parameters["drive-cost"] == 0.04  # the agent's
    tracer = ListTracer()
    result = run_in_world(problem, "knowledge", dynamics=world, tracer=tracer)
    assert result.success
    assert result.replans >= 1
    assert [d.reason for _, d in result.divergences][0] == "^battery"
    found = [e for e in tracer.events if isinstance(e, DivergenceFound)]
    assert found and found[0].reason == "^battery"
    # The world leaves less battery than the agent's own knowledge would.
    same = run_in_world(problem, "knowledge")
    assert battery(result.states[-1]) < battery(same.states[-1]) - 0.05


def battery(state: Percepts) -> float:
    robot = state.get("robot", "V1")
    value = robot.attr("battery") if robot is not None else None
    assert isinstance(value, float)
    return value


def test_a_faster_drain_is_replanned_in_recharge_and_succeeds_where_it_can(
    tmp_path: Path,
) -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    mild = run_in_world(
        problem, "knowledge", dynamics=load_world(problem, drain_world(tmp_path, 1.2))
    )
    assert mild.success and mild.replans >= 1
    # 30% faster: the agent charges only as much as its knowledge says the
    # carpet needs, so it diverges and replans, and can never finish.
    harsh = run_in_world(
        problem,
        "knowledge",
        dynamics=load_world(problem, drain_world(tmp_path, 1.3)),
        options=Options(cycle_limit=200),
    )
    assert not harsh.success and harsh.replans >= 2


def test_a_surprise_that_breaks_a_constraint_is_a_violation_and_replanned() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    surprise = parse_surprise("set:V1:battery=0.1@3")
    result = run_in_world(
        problem, surprises=(surprise,), options=Options(cycle_limit=300)
    )
    # battery-low: one episode from the surprise until the dock charges it,
    # another on the way back from C1, which the new plan predicted.
    assert result.success and result.violations == 2
    assert not result.clean
    assert result.divergences[0][1].reason == "^battery"
    assert result.divergences[0][0] == 3


def test_a_constraint_can_be_declared_a_cost(tmp_path: Path) -> None:
    vacuum = pugu.domains.resolve("vacuum/vacuum").read_text()
    cost = vacuum.replace(
        "(cond ((< ?b $low-battery) -1.0) (t 0.0))\n   :type maintenance",
        "(cond ((< ?b $low-battery) -1.0) (t 0.0))\n   :type maintenance\n"
        "   :violation nil",
    )
    assert cost != vacuum
    (tmp_path / "vacuum.pug").write_text(cost)
    recharge = pugu.domains.resolve("vacuum/recharge").read_text()
    (tmp_path / "recharge.pug").write_text(
        recharge.replace("../vacuum.pug", "vacuum.pug")
    )
    problem = pugu.load_scenario(str(tmp_path / "recharge.pug"))
    surprise = parse_surprise("set:V1:battery=0.1@3")
    result = run_in_world(
        problem, surprises=(surprise,), options=Options(cycle_limit=300)
    )
    assert result.violations == 0


def test_the_attribute_monitor_uses_declared_and_derived_tolerances() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    monitor = AttributeMonitor.of(problem, declared_profile(problem).scaled(4.0))
    assert monitor.tolerance("robot", "x") == pytest.approx(0.2)  # 5 x 0.04
    assert monitor.tolerance("robot", "battery") == FLOOR  # 5 x 0.008 < floor
    quiet = AttributeMonitor.of(problem, Profile())
    base = Percepts.of([Percept.make("robot", "V1", {"x": 1.0, "speed": 0.3})])
    near = Percepts.of([Percept.make("robot", "V1", {"x": 1.04, "speed": -0.3})])
    far = Percepts.of([Percept.make("robot", "V1", {"x": 1.2, "speed": 0.3})])
    assert quiet(near, base) is None  # within 0.05; ^speed is a control
    found = quiet(far, base)
    assert found is not None and found.reason == "^x"
    assert found.amount == pytest.approx(0.2)
    gone = quiet(Percepts.of([]), base)
    assert gone is not None and gone.reason == "entity gone"


def test_worlds_that_cannot_run_a_scenario_say_why() -> None:
    vacuum = pugu.load_scenario("vacuum/recharge")
    reason = unfit("builtin", vacuum)
    assert reason is not None
    assert "no ^move-rate or ^turn-rate" in reason and "--world knowledge" in reason
    with pytest.raises(PugError, match="irsim world cannot run"):
        run_in_world(vacuum, "irsim")
    rover = pugu.load_scenario("rover/navigation")
    assert chosen_world(rover, "auto") == "builtin"
    assert unfit("knowledge", rover) is None  # the rover's processes run too


def test_the_rover_runs_in_the_knowledge_world_too() -> None:
    result = run_in_world(pugu.load_scenario("rover/navigation"), "knowledge")
    assert result.success and result.replans == 0 and result.violations == 0
