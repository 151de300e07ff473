from __future__ import annotations

import pytest
from helpers import rover, start_state

from pugu.inference import infer
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts, percept_changes


def test_paper_worked_numbers_for_robot_at_and_robot_oblique() -> None:
    state = start_state(rover("obstacles"))
    at = state.beliefs.get(("robot-at", ("R1", "O1")))
    oblique = state.beliefs.get(("robot-oblique", ("R1", "O1")))
    assert at is not None and oblique is not None
    assert at.veracity == pytest.approx(0.853, abs=5e-4)
    assert at.attr("distance") == pytest.approx(2.0156, abs=1e-4)
    assert oblique.veracity == 1.0
    assert oblique.attr("angle") == pytest.approx(-7.125, abs=1e-4)


def test_navigation_initial_beliefs() -> None:
    state = start_state(rover("navigation"))
    got = {b.text(): round(b.veracity, 6) for b in state.beliefs}
    assert got == {
        "(robot-at ^id (R1 O1))": 0.755,  # b = 3 - 0.55 = 2.45
        "(robot-facing ^id (R1 O1))": round(1 - 60 / 180, 6),
        "(robot-oblique ^id (R1 O1))": round(1 - 15 / 135, 6),
    }


def _scene(*objects: tuple[str, str, float, float]) -> Percepts:
    percepts = [
        Percept.make(
            "robot", "R1", {"radius": 0.15, "move-rate": 0.0, "turn-rate": 0.0}
        )
    ]
    for ident, kind, distance, angle in objects:
        percepts.append(
            Percept.make(
                "object",
                ident,
                {"type": kind, "distance": distance, "angle": angle, "radius": 0.4},
            )
        )
    return Percepts.of(percepts)


def test_veracity_is_clamped_to_one_when_objects_overlap() -> None:
    problem = rover("navigation")
    state = infer(problem.kb, _scene(("O1", "target", 0.3, 0.0)), problem.settings)
    belief = state.beliefs.get(("robot-at", ("R1", "O1")))
    assert belief is not None and belief.veracity == 1.0


def test_inference_threshold_drops_weak_beliefs() -> None:
    problem = rover("navigation", inference_threshold=0.8)
    state = infer(problem.kb, _scene(("O1", "target", 3.0, 60.0)), problem.settings)
    assert state.beliefs.get(("robot-at", ("R1", "O1"))) is None  # 0.755 <= 0.8
    assert state.beliefs.get(("robot-oblique", ("R1", "O1"))) is not None


def test_constant_attribute_filters_and_missing_attribute_means_no_match() -> None:
    problem = rover("navigation")
    percepts = Percepts.of(
        [
            *_scene(("O1", "target", 2.0, 5.0), ("O2", "obstacle", 2.0, 5.0)).items,
            Percept.make(
                "object", "O3", {"distance": 2.0, "angle": 5.0, "radius": 0.4}
            ),
        ]
    )
    state = infer(problem.kb, percepts, problem.settings)
    approaching = {b.ids for b in state.beliefs.with_predicate("approaching")}
    assert approaching == {("R1", "O2")}  # O1 is a target, O3 has no ^type
    # robot-oblique needs only ^angle, so all three objects have one
    oblique = {b.ids for b in state.beliefs.with_predicate("robot-oblique")}
    assert oblique == {("R1", "O1"), ("R1", "O2"), ("R1", "O3")}


def test_beliefs_are_sorted_and_one_per_key() -> None:
    problem = rover("obstacles")
    state = start_state(problem)
    keys = [b.key for b in state.beliefs]
    assert keys == sorted(keys)
    assert len(keys) == len(set(keys))


# ------------------------------------------------ what changed between states


def _blobs(**values: dict[str, float | str]) -> Percepts:
    return Percepts.of(
        [Percept.make("blob", name, attrs) for name, attrs in values.items()]
    )


def test_percept_changes_name_the_attributes_whose_values_changed() -> None:
    before = _blobs(B1={"x": 1.0, "y": 0.0}, B2={"x": 2.0})
    assert percept_changes(before, before) == (frozenset(), frozenset())
    moved = _blobs(B1={"x": 1.5, "y": 0.0}, B2={"x": 2.0})
    assert percept_changes(before, moved) == (frozenset(), {("blob", "x")})
    signed = _blobs(B1={"x": 1.0, "y": -0.0}, B2={"x": 2.0})  # -0.0 is a change
    assert percept_changes(before, signed) == (frozenset(), {("blob", "y")})
    renamed = _blobs(B1={"x": 1.0, "z": 0.0}, B2={"x": 2.0})
    assert percept_changes(before, renamed) == ({"blob"}, frozenset())
    assert percept_changes(before, _blobs(B1={"x": 1.0, "y": 0.0})) is None
    assert percept_changes(before, _blobs(B1={"x": 1.0}, B3={"x": 2.0})) is None


def test_incremental_inference_with_found_changes_equals_a_fresh_one() -> None:
    problem = rover("obstacles")
    state = start_state(problem)
    moved = Percepts.of(
        [
            p.replaced({"distance": float(p.attr("distance") or 0.0) - 0.5})
            if p.kind == "object"
            else p
            for p in state.percepts.items
        ]
    )
    again = infer(problem.kb, moved, problem.settings, since=state)
    fresh = infer(problem.kb, moved, problem.settings)
    assert [b.to_json() for b in again.beliefs] == [b.to_json() for b in fresh.beliefs]
