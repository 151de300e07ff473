"""The ir-sim world (``pip install 'pugu[sim]'``): adapter, execution, CLI.

Skipped as a whole when ir-sim is not installed.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from helpers import MOVE, TURN, number, straight_scenario

import pugu
from pugu.cli import main
from pugu.errors import PugError
from pugu.execution.execute import execute
from pugu.execution.worlds import WORLDS, run_in_world
from pugu.world.builtin import BuiltinWorld
from pugu.world.environment import Environment, Truth
from pugu.world.irsim import IrsimWorld
from pugu.world.irsim_scene import MISSING, STEP_TIME, load_irsim, robot_limits
from pugu.world.noise import DEFAULT
from pugu.world.surprise import parse_surprise

try:  # pytest.importorskip("irsim"), without ir-sim's import-time printing
    load_irsim()
except PugError:
    pytest.skip(MISSING, allow_module_level=True)

SCENARIOS = ("navigation", "obstacles", "delivery", "selection")


def _y_at(path: tuple[Truth, ...], x: float) -> float:
    return min(path, key=lambda t: abs(t.x - x)).y


def test_irsim_is_a_world_and_an_environment() -> None:
    assert "irsim" in WORLDS
    with IrsimWorld(pugu.load_scenario("rover/obstacles")) as world:
        environment: Environment = world
        assert environment.collisions == 0
        places = {p.ident: (p.x, p.y) for p in world.truth().places}
        assert places["O1"] == pytest.approx((2.0, -0.25))
        assert number(world, "O1", "distance") == pytest.approx(2.0155644)


def test_limits_fit_the_caps_and_one_cycle_is_one_step() -> None:
    problem = pugu.load_scenario("rover/obstacles")
    limits = robot_limits(problem)
    assert STEP_TIME == 1.0
    assert limits.vel_max == pytest.approx((0.55, math.radians(16.5)))
    assert limits.vel_min == pytest.approx((-0.55, -math.radians(16.5)))
    assert limits.acce[0] >= 2 * 0.55 / STEP_TIME  # never binds
    with IrsimWorld(problem) as world:
        world.act({MOVE: 0.5, TURN: 10.0})
        truth = world.truth()
        assert (truth.x, truth.y, truth.heading) == pytest.approx((0.5, 0.0, 10.0))
        assert number(world, "O3", "angle") == pytest.approx(-10.0)
        world.act({MOVE: 5.0})  # beyond ir-sim's velocity limit: clipped
        assert world.truth().x == pytest.approx(0.5 + 0.55 * math.cos(math.radians(10)))


def test_a_collision_is_read_from_irsim_once_per_contact_episode() -> None:
    with IrsimWorld(pugu.load_scenario("rover/obstacles")) as world:
        for _ in range(3):
            world.act({MOVE: 0.5})  # (1.5, 0): just clear of O1 at (2, -0.25)
        assert world.collisions == 0
        world.act({MOVE: 0.25})  # (1.75, 0): in contact
        assert [b.name for b in world.robot.collision_obj] == ["O1"]
        world.act({MOVE: 0.25})  # the same episode
        assert world.collisions == 1
        world.act({MOVE: 0.5})  # (2.5, 0): clear again, and not stopped
        assert world.truth().x == pytest.approx(2.5)
        world.act({MOVE: -0.5})  # back into contact: a second episode
        assert world.collisions == 2


def test_sensors_and_sites_are_not_obstacles() -> None:
    problem = pugu.load_scenario("rover/delivery")
    with IrsimWorld(problem) as world:
        sensor, site = (e for i in ("S1", "O1") for e in world.entities if e.ident == i)
        assert sensor.body.unobstructed and site.body.unobstructed
        assert world.robot.geometry.intersects(sensor.body.geometry)  # carried
        for _ in range(4):
            world.act({TURN: 15.0})  # to face the site, 60 degrees left
        for _ in range(6):
            world.act({MOVE: 0.5})  # onto the site, 3 units away
        assert number(world, "O1", "distance") == pytest.approx(0.0, abs=1e-9)
        assert world.robot.geometry.intersects(site.body.geometry)
        assert world.robot.geometry.intersects(sensor.body.geometry)
        assert world.collisions == 0
    assert run_in_world(problem, "irsim").collisions == 0


def test_a_held_sensor_follows_the_gripper_in_irsim() -> None:
    with IrsimWorld(pugu.load_scenario("rover/delivery")) as world:
        world.act({MOVE: 0.5, TURN: 15.0})
        sensor = next(e for e in world.entities if e.ident == "S1")
        assert sensor.position == pytest.approx((0.5, 0.0))
        assert number(world, "S1", "distance") == 0.0
        world.act({("sensor", "S1", "grip-rate"): -1.0})
        world.act({MOVE: 0.5})
        assert number(world, "S1", "distance") == pytest.approx(0.5)
        world.act({("sensor", "S1", "grip-rate"): 1.0})
        assert number(world, "S1", "held") == 0.0  # out of reach
        world.act({MOVE: -0.5})
        world.act({("sensor", "S1", "grip-rate"): 1.0})
        assert number(world, "S1", "held") == 1.0


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_paper_scenario_succeeds_in_irsim_without_noise(name: str) -> None:
    result = run_in_world(
        pugu.load_scenario(f"rover/{name}", avoid_margin=0.2), "irsim"
    )
    assert result.success
    assert result.collisions == 0
    assert result.replans == 0


def test_the_irsim_path_passes_the_obstacles_on_the_planned_sides() -> None:
    problem = pugu.load_scenario("rover/obstacles", avoid_margin=0.2)
    result = run_in_world(problem, "irsim")
    assert _y_at(result.path, 2.0) > -0.25 + 0.55  # O1 on its left
    assert _y_at(result.path, 4.5) < 0.45 - 0.55  # O2 on its right


def test_irsim_agrees_with_the_builtin_world_under_the_same_noise() -> None:
    problem = pugu.load_scenario("rover/obstacles", avoid_margin=0.2)
    noise = DEFAULT.scaled(2)
    builtin = execute(problem, BuiltinWorld(problem, noise=noise, seed=5))
    simulated = run_in_world(problem, "irsim", noise=noise, seed=5)
    assert simulated.cycles == builtin.cycles
    assert simulated.replans == builtin.replans
    for a, b in zip(simulated.path, builtin.path, strict=True):
        assert (a.x, a.y, a.heading) == pytest.approx((b.x, b.y, b.heading), abs=1e-9)


def test_irsim_runs_are_seeded() -> None:
    problem = pugu.load_scenario("rover/navigation")
    runs = [run_in_world(problem, "irsim", noise=DEFAULT, seed=s) for s in (1, 1, 2)]
    assert runs[0] == runs[1]
    assert runs[0].path != runs[2].path


def test_a_surprise_obstacle_across_the_path_is_avoided_by_replanning(
    tmp_path: Path,
) -> None:
    problem = pugu.load_scenario(straight_scenario(tmp_path), avoid_margin=0.2)
    surprise = parse_surprise("add:O9:4.0,0.1,0.4@3")
    result = run_in_world(problem, "irsim", surprises=(surprise,))
    assert result.success
    assert result.collisions == 0
    assert result.replans == 1
    assert result.divergences[0][1].reason == "new entity"
    assert _y_at(result.path, 4.0) < 0.1 - 0.55  # avoided on the right


def test_a_moved_obstacle_is_passed_after_one_replan() -> None:
    problem = pugu.load_scenario("rover/obstacles", avoid_margin=0.2)
    surprise = parse_surprise("move:O2:5.0,0.45@15")
    result = run_in_world(problem, "irsim", surprises=(surprise,))
    assert result.success and result.collisions == 0 and result.replans == 1
    assert {p.ident: (p.x, p.y) for p in result.path[-1].places}["O2"] == (5.0, 0.45)


def test_an_obstacle_dropped_on_the_robot_is_counted(tmp_path: Path) -> None:
    problem = pugu.load_scenario(straight_scenario(tmp_path))
    surprise = parse_surprise("add:O9:2.0,0.0,0.5@4")  # where the robot is then
    result = run_in_world(problem, "irsim", surprises=(surprise,))
    assert result.collisions == 1


def test_a_surprise_can_resize_an_existing_obstacle() -> None:
    problem = pugu.load_scenario("rover/obstacles")
    changes = (parse_surprise("add:O1:0.4,0.0,0.3@1"),)
    with IrsimWorld(problem, surprises=changes) as world:
        world.act({})
        assert world.collisions == 1
        assert {p.ident: p.radius for p in world.truth().places}["O1"] == 0.3


def run_json(args: list[str], capsys: pytest.CaptureFixture[str]) -> dict[str, Any]:
    code = main(args)
    body: dict[str, Any] = json.loads(capsys.readouterr().out)
    assert code == 0, body
    return body


def test_run_json_in_irsim_has_the_builtin_fields(
    capsys: pytest.CaptureFixture[str],
) -> None:
    args = ["run", "rover/obstacles", "--json"]
    builtin = run_json(args, capsys)
    simulated = run_json([*args, "--world", "irsim"], capsys)
    assert simulated.keys() == builtin.keys()
    assert simulated["world"] == "irsim"
    assert simulated["success"] is True and simulated["collisions"] == 0


def test_evaluate_in_irsim_with_noise(capsys: pytest.CaptureFixture[str]) -> None:
    args = ["evaluate", "rover/obstacles", "rover/delivery", "--world", "irsim"]
    args += ["--runs", "3", "--noise", "1", "--set", "avoid-margin=0.2", "--json"]
    body = run_json(args, capsys)
    assert body["world"] == "irsim"
    for result in body["results"]:
        assert result["runs"] == 3
        assert result["success_rate"] == 1.0
        assert result["collisions"] == 0


def test_run_in_irsim_draws_a_picture_headless(tmp_path: Path) -> None:
    png = tmp_path / "run.png"
    assert main(["run", "rover/navigation", "--world", "irsim", "-o", str(png)]) == 0
    assert png.read_bytes()[:4] == b"\x89PNG"


@pytest.mark.slow
def test_run_in_irsim_animates_headless(tmp_path: Path) -> None:
    gif = tmp_path / "run.gif"
    args = ["run", "rover/navigation", "--world", "irsim", "--animate", str(gif)]
    assert main(args) == 0
    assert gif.read_bytes()[:3] == b"GIF"


def test_a_fresh_process_prints_only_json(tmp_path: Path) -> None:
    """ir-sim prints while it is imported; none of it may reach stdout."""
    args = ["run", "rover/navigation", "--world", "irsim", "--json"]
    done = subprocess.run(
        [sys.executable, "-m", "pugu", *args],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={"PATH": "/usr/bin:/bin"},
        check=False,
    )
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["world"] == "irsim"


def test_a_missing_extra_gives_a_clean_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setitem(sys.modules, "irsim", None)  # import irsim now fails
    with pytest.raises(PugError, match=r"pip install 'pugu\[sim\]'"):
        run_in_world(pugu.load_scenario("rover/navigation"), "irsim")
    assert main(["run", "rover/navigation", "--world", "irsim"]) == 2
    err = capsys.readouterr().err
    assert MISSING in err and "Traceback" not in err
