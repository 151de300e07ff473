"""The infer, simulate and plan commands: exit codes and --json fields."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from helpers import expected_text

from pugu.cli import main
from pugu.cli.options import SCHEMA_VERSION
from pugu.domains import DOMAINS_DIR


def run_json(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, dict]:  # type: ignore[type-arg]
    code = main([*args, "--json"])
    out = capsys.readouterr().out
    return code, json.loads(out)


def test_infer_json_lists_beliefs(capsys: pytest.CaptureFixture[str]) -> None:
    code, data = run_json(capsys, "infer", "rover/obstacles")
    assert code == 0
    assert data["schema_version"] == SCHEMA_VERSION
    beliefs = {b["text"]: b for b in data["beliefs"]}
    at = beliefs["(robot-at ^id (R1 O1))"]
    assert at["predicate"] == "robot-at" and at["id"] == ["R1", "O1"]
    assert at["veracity"] == pytest.approx(0.853, abs=5e-4)
    assert set(at["attributes"]) == {"distance"}
    assert [f["file"] for f in data["inputs"]] == ["rover.pug", "obstacles.pug"]


def test_infer_prints_a_table(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["infer", "rover/navigation"]) == 0
    out = capsys.readouterr().out
    assert "(robot-oblique ^id (R1 O1))" in out and "0.8889" in out


def test_simulate_json_fields(capsys: pytest.CaptureFixture[str]) -> None:
    code, data = run_json(
        capsys, "simulate", "rover/navigation", "--intention", "(turn-to-oblique R1 O1)"
    )
    assert code == 0
    assert data["steps"] == 33 and data["satisfied"] is True
    assert data["utility"] == 0.0 and data["negative_utility"] == []
    assert len(data["states"]) == 33
    first = data["states"][0]
    assert set(first) >= {"step", "percepts", "beliefs", "controls"}
    robot = next(p for p in first["percepts"] if p["type"] == "robot")
    assert robot == {
        "type": "robot",
        "id": "R1",
        "attributes": {"move-rate": 0.0, "radius": 0.15, "turn-rate": 0.0},
    }
    turn = next(c for c in first["controls"] if c["attribute"] == "turn-rate")
    assert turn["value"] == pytest.approx(10.0 * 15.0 / 135.0)


def test_simulate_reports_both_obstacles(capsys: pytest.CaptureFixture[str]) -> None:
    code, data = run_json(
        capsys, "simulate", "rover/obstacles", "--intention", "(move-to R1 O3)"
    )
    assert code == 0
    sources = {(n["motive"], n["belief"]) for n in data["negative_utility"]}
    assert sources == {
        ("approaching", "(approaching ^id (R1 O1))"),
        ("approaching", "(approaching ^id (R1 O2))"),
    }
    assert all(isinstance(n["step"], int) for n in data["negative_utility"])


def test_simulate_json_names_what_the_run_hits(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # The README's "hits O1 and O2", said by the JSON itself (issue 24).
    code, data = run_json(
        capsys, "simulate", "rover/obstacles", "--intention", "(move-to R1 O3)"
    )
    assert code == 0
    first = data["negative_utility"][0]
    assert first == {
        "step": 5,
        "motive": "approaching",
        "belief": "(approaching ^id (R1 O1))",
        "ids": ["R1", "O1"],
        "value": -20.0,
    }
    assert data["negative_sources"] == [
        {
            "belief": "(approaching ^id (R1 O1))",
            "motive": "approaching",
            "ids": ["R1", "O1"],
            "first_step": 5,
            "utility": -80.0,
            "states": 4,
        },
        {
            "belief": "(approaching ^id (R1 O2))",
            "motive": "approaching",
            "ids": ["R1", "O2"],
            "first_step": 18,
            "utility": -120.0,
            "states": 6,
        },
    ]
    # with the +10 of reaching O3: -80 - 120 + 10
    assert sum(s["utility"] for s in data["negative_sources"]) + 10 == data["utility"]


BIG_OBSTACLE = """(scenario big :knowledge ("ROVER")
 :percepts ((robot ^id R1 ^radius 0.15)
            (object ^id O1 ^type obstacle ^distance 3.0 ^angle 3.0 ^radius 1.0)
            (object ^id O3 ^type target ^distance 7.5 ^angle 0 ^radius 0.4))
 :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))
 :goals ((robot-at ^id (R1 O3))))
"""


def test_simulate_summary_is_not_wrapped_and_says_how_many_more(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], update_golden: bool
) -> None:
    # Standard output is not a terminal here (rich's console is 80 columns
    # wide then): the summary line stays whole, and the cut list says how
    # many events it leaves out.
    scenario = tmp_path / "big.pug"
    rover = DOMAINS_DIR / "rover" / "rover.pug"
    scenario.write_text(BIG_OBSTACLE.replace("ROVER", str(rover)), encoding="utf-8")
    assert main(["simulate", str(scenario), "--intention", "(move-to R1 O3)"]) == 0
    out = capsys.readouterr().out
    summary = out.splitlines()[2]
    assert len(summary) > 80
    assert summary.endswith("negative-utility events: 11")
    head = "\n".join(out.splitlines()[:15]) + "\n"
    assert head == expected_text(__file__, "simulate-summary", head, update_golden)
    assert "  ... and 1 more (--json lists them all)" in out


def test_simulate_with_explicit_target_and_set(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, data = run_json(
        capsys,
        "simulate",
        "rover/navigation",
        "--intention",
        "(turn-to-oblique R1 O1)",
        "--target",
        "(robot-oblique ^id (R1 O1))",
        "--set",
        "satisfaction-threshold=0.98",
    )
    assert code == 0 and data["steps"] == 24  # rover-domain.md 2.2


def test_simulate_unsatisfied_exits_1(capsys: pytest.CaptureFixture[str]) -> None:
    code, data = run_json(
        capsys,
        "simulate",
        "rover/navigation",
        "--intention",
        "(turn-to-oblique R1 O1)",
        "--set",
        "step-limit=5",
    )
    assert code == 1 and data["satisfied"] is False and data["steps"] == 5


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--intention", "(fly R1)"], "unknown skill 'fly'"),
        (["--intention", "(move-to R1)"], "takes 2 entities"),
        (["--intention", "move-to R1 O1"], "bad intention"),
        (["--intention", "(move-to R1 O1)", "--set", "nope=1"], "unknown setting"),
        (
            ["--intention", "(move-to R1 O1)", "--set", "step-limit=x"],
            "expected a number",
        ),
    ],
)
def test_simulate_bad_input_exits_2(
    capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    assert main(["simulate", "rover/navigation", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_plan_json_fields(capsys: pytest.CaptureFixture[str]) -> None:
    code, data = run_json(capsys, "plan", "rover/delivery")
    assert code == 0 and data["status"] == "solved"
    (plan,) = data["plans"]
    assert set(plan) >= {
        "rank",
        "average_utility",
        "utility",
        "steps",
        "motion_plans",
        "tree",
    }
    assert [m["intentions"] for m in plan["motion_plans"]] == [
        ["(turn-to-oblique R1 O1)"],
        ["(move-to R1 O1)"],
        ["(deposit R1 S1 O1)"],
    ]
    assert plan["motion_plans"][2] == {
        "intentions": ["(deposit R1 S1 O1)"],
        "target": "(sensor-at ^id (S1 O1))",
        "steps": 2,
        "utility": 10.0,
    }
    tree = plan["tree"]
    assert set(tree) == {
        "initial",
        "goals",
        "down",
        "before",
        "mplan",
        "after",
        "right",
        "final",
        "forward",
    }
    assert tree["forward"] is False  # retrieved by means-ends analysis
    assert tree["mplan"] == ["(deposit R1 S1 O1)"] and tree["right"] is None
    assert tree["down"]["down"]["mplan"] == ["(turn-to-oblique R1 O1)"]
    assert set(data["stats"]) >= {"nodes", "simulations", "seconds"}


def test_plan_limit_exit_code(capsys: pytest.CaptureFixture[str]) -> None:
    code, data = run_json(capsys, "plan", "rover/selection", "--set", "node-limit=3")
    assert code == 3 and data["status"] == "limit_reached"


def test_plan_prints_table3(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["plan", "rover/navigation"]) == 0
    out = capsys.readouterr().out
    assert "Mplan:   ((turn-to-oblique R1 O1))" in out
    assert "status: solved" in out


def test_json_is_byte_identical_apart_from_seconds(
    capsys: pytest.CaptureFixture[str],
) -> None:
    outputs = []
    for _ in range(2):
        _, data = run_json(capsys, "plan", "rover/obstacles")
        data["stats"].pop("seconds")
        outputs.append(json.dumps(data, sort_keys=True))
    assert outputs[0] == outputs[1]
