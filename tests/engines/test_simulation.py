from __future__ import annotations

import math

import pytest
from helpers import intention, primary_target, rover, run, start_state

from pugu.inference import infer
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.processing import compute_controls, process_changes, write_controls
from pugu.simulation import Ending, simulate, trajectory

THETA = 0.99


def _wrap(angle: float) -> float:
    return angle + 360.0 * math.floor((180.0 - angle) / 360.0)


def _plain_turn_states(angle: float) -> int:
    """States of turn-to-oblique, from the paper's equations in plain Python."""
    states = 1
    while True:
        excess = abs(angle) - 45.0
        veracity = 1.0 if excess <= 0 else 1.0 - excess / 135.0
        if veracity >= THETA:
            return states
        turn = 10.0 * math.copysign(1.0, angle) * (1.0 - veracity)
        angle -= max(-15.0, min(15.0, turn))
        states += 1


def _plain_move_states(distance: float, angle: float) -> int:
    """States of move-to (radii 0.15 and 0.4): translate, then rotate."""
    states = 1
    while True:
        gap = distance - 0.55
        veracity = min(1.0, max(0.0, (10.0 - gap) / 10.0)) if gap <= 10 else 0.0
        if veracity >= THETA:
            return states
        mismatch = 1.0 - veracity
        move = max(-0.5, min(0.5, 0.5 * mismatch))
        turn = max(-15.0, min(15.0, angle * mismatch))
        x = distance * math.cos(math.radians(angle)) - move
        y = distance * math.sin(math.radians(angle))
        distance = math.hypot(x, y)
        angle = _wrap(math.degrees(math.atan2(y, x)) - turn)
        states += 1


def _scene(distance: float, angle: float) -> Percepts:
    return Percepts.of(
        [
            Percept.make(
                "robot", "R1", {"radius": 0.15, "move-rate": 0.0, "turn-rate": 0.0}
            ),
            Percept.make(
                "object",
                "O1",
                {"type": "target", "distance": distance, "angle": angle, "radius": 0.4},
            ),
        ]
    )


def test_basic_navigation_takes_33_then_65_states() -> None:
    problem = rover("navigation")
    turn = run(problem, start_state(problem), "turn-to-oblique R1 O1")
    assert (turn.steps, turn.ending) == (33, Ending.SATISFIED)
    move = run(problem, turn.final, "move-to R1 O1")
    assert (move.steps, move.ending) == (65, Ending.SATISFIED)
    obj = move.final.percepts.get("object", "O1")
    assert obj is not None
    assert obj.attr("distance") == pytest.approx(0.6469, abs=1e-4)
    assert obj.attr("angle") == pytest.approx(1.323, abs=1e-3)


@pytest.mark.parametrize("angle", [60.0, 75.0, -120.0, 50.0, -46.0, 170.0, 30.0])
def test_turn_counts_match_the_closed_form(angle: float) -> None:
    problem = rover("navigation")
    state = infer(problem.kb, _scene(3.0, angle), problem.settings)
    assert run(problem, state, "turn-to-oblique R1 O1").steps == _plain_turn_states(
        angle
    )


@pytest.mark.parametrize(
    ("distance", "angle"),
    [(3.0, 46.278), (3.0, 30.0), (5.0, 10.0), (2.0, -40.0), (8.0, 0.0), (1.2, 44.0)],
)
def test_move_counts_match_the_closed_form(distance: float, angle: float) -> None:
    problem = rover("navigation")
    state = infer(problem.kb, _scene(distance, angle), problem.settings)
    result = run(problem, state, "move-to R1 O1")
    assert result.steps == _plain_move_states(distance, angle)


def test_move_to_controls_from_the_papers_example() -> None:
    # veracity 0.7 means a gap of 3.0: distance 3.55 with radii 0.15 and 0.4
    problem = rover("navigation")
    state = infer(problem.kb, _scene(3.55, 20.0), problem.settings)
    sums, active = compute_controls(problem, state, [intention("move-to R1 O1")])
    assert active[0].mismatch == pytest.approx(0.3)
    assert sums[("robot", "R1", "move-rate")] == pytest.approx(0.15)
    assert sums[("robot", "R1", "turn-rate")] == pytest.approx(6.0)


def test_turn_relative_shifts_bearings_against_the_turn() -> None:
    # the paper's example with the sign fixed (errata): turning right by 3.5
    problem = rover("navigation")
    state = infer(problem.kb, _scene(3.0, -30.0), problem.settings)
    percepts, _ = write_controls(
        problem, state.percepts, {("robot", "R1", "turn-rate"): -3.5}
    )
    deltas = process_changes(problem, percepts, state)
    assert -30.0 + deltas[("object", "O1", "angle")] == pytest.approx(-26.5)


def test_controls_are_summed_then_capped() -> None:
    problem = rover("obstacles")
    state = start_state(problem)
    intentions = [intention("move-to R1 O3"), intention("avoid-on-left R1 O1")]
    sums, active = compute_controls(problem, state, intentions)
    assert len(active) == 2
    raw = sum(
        value
        for a in active
        for (_, _, attr), value in a.controls
        if attr == "turn-rate"
    )
    assert sums[("robot", "R1", "turn-rate")] == pytest.approx(raw)
    _, written = write_controls(problem, state.percepts, sums)
    assert written[("robot", "R1", "turn-rate")] == min(15.0, raw)
    capped = rover("obstacles", avoid_gain=500.0)
    sums, _ = compute_controls(capped, start_state(capped), intentions)
    _, written = write_controls(capped, state.percepts, sums)
    assert sums[("robot", "R1", "turn-rate")] > 15.0
    assert written[("robot", "R1", "turn-rate")] == 15.0


def test_move_to_alone_collides_with_both_obstacles() -> None:
    problem = rover("obstacles")
    result = run(problem, start_state(problem), "move-to R1 O3")
    assert result.satisfied
    assert {e.key[1] for e in result.negative} == {("R1", "O1"), ("R1", "O2")}
    assert min(e.step for e in result.negative) == 5
    assert result.utility == pytest.approx(-190.0)


def test_simulation_stops_at_the_step_limit() -> None:
    problem = rover("navigation", step_limit=10)
    result = run(problem, start_state(problem), "turn-to-oblique R1 O1")
    assert (result.steps, result.ending) == (10, Ending.STEP_LIMIT)


def test_simulation_stops_when_nothing_changes() -> None:
    # move-to cannot start: robot-oblique fails at 60 degrees, so nothing moves
    problem = rover("navigation")
    result = run(problem, start_state(problem), "move-to R1 O1")
    assert (result.steps, result.ending) == (1, Ending.STILL)


def test_trajectory_regenerates_identically() -> None:
    problem = rover("obstacles")
    state = start_state(problem)
    intentions = [intention("move-to R1 O3"), intention("avoid-on-left R1 O1")]
    target = primary_target(problem, intentions[0])
    one = list(trajectory(problem, state.percepts, intentions, target))
    two = list(trajectory(problem, state.percepts, intentions, target))
    assert one == two
    assert simulate(problem, state.percepts, intentions, target).final == one[-1].state


def _world(steps: list, sensor: str) -> list[tuple[float, float]]:  # type: ignore[type-arg]
    """The sensor's world position at each step, integrating the robot's pose."""
    x = y = heading = 0.0
    positions = []
    for step in steps:
        percept = step.state.percepts.get("sensor", sensor)
        d, a = percept.attr("distance"), percept.attr("angle")
        positions.append(
            (
                x + d * math.cos(math.radians(heading + a)),
                y + d * math.sin(math.radians(heading + a)),
            )
        )
        controls = dict(((k, i, attr), v) for (k, i, attr), v in step.controls)
        move = controls.get(("robot", "R1", "move-rate"), 0.0)
        turn = controls.get(("robot", "R1", "turn-rate"), 0.0)
        x += move * math.cos(math.radians(heading))
        y += move * math.sin(math.radians(heading))
        heading += turn
    return positions


def test_held_sensor_keeps_its_egocentric_position() -> None:
    problem = rover("delivery")
    state = start_state(problem)
    turn = run(problem, state, "turn-to-oblique R1 O1")
    steps = list(
        trajectory(
            problem,
            turn.final.percepts,
            [intention("move-to R1 O1")],
            primary_target(problem, intention("move-to R1 O1")),
        )
    )
    assert len(steps) == 65
    for step in steps:
        sensor = step.state.percepts.get("sensor", "S1")
        assert sensor is not None
        assert (sensor.attr("distance"), sensor.attr("angle"), sensor.attr("held")) == (
            0.0,
            0.0,
            1.0,
        )


def test_deposited_sensor_stays_put_in_the_world() -> None:
    from pugu.task import plan_task

    problem = rover("selection")
    best = plan_task(problem).plans[0]
    deposit, later = best.motion_plans[2], best.motion_plans[3:5]
    assert deposit.primary == intention("deposit R1 S1 O1")
    held = deposit.final.percepts.get("sensor", "S1")
    assert held is not None and held.attr("held") == 0.0
    steps = [s for m in later for s in m.trajectory(problem)]
    positions = _world(steps, "S1")
    for position in positions:
        assert position == pytest.approx(positions[0], abs=1e-9)
    robot_path = _world(steps, "S2")  # S2 is still held: it moves with the robot
    assert math.dist(robot_path[0], robot_path[-1]) > 1.0
