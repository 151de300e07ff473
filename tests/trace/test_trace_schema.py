"""The trace schema, trace levels, and what every trace and --json output carries."""

from __future__ import annotations

import json
from dataclasses import fields
from pathlib import Path
from typing import Any

import pytest
from jsonschema import Draft202012Validator

from pugu import __version__
from pugu.cli import main
from pugu.cli.options import SCHEMA_VERSION
from pugu.trace.events import (
    EVENTS,
    RunFinished,
    SimulationFinished,
    StateSimulated,
    TaskNode,
    TraceLevel,
    event_from_json,
    source_summary,
)
from pugu.trace.schema import check_event, check_trace_file, trace_schema
from pugu.trace.tracer import ListTracer


def events_of(path: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in path.read_text().splitlines()]


def as_json(value: object) -> Any:
    """`value` as it reads back from a trace line."""
    return json.loads(json.dumps(value))


LEVELS = ("plan", "sim", "all")


def plan_trace(folder: Path, scenario: str, level: str, *args: str) -> Path:
    path = folder / f"{scenario.replace('/', '-')}-{level}.jsonl"
    code = main(["plan", scenario, "--trace", str(path), "--trace-level", level, *args])
    assert code in (0, 1, 3)
    return path


@pytest.fixture(scope="module")
def obstacles(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """Traces of the obstacle scenario at each level, made once."""
    folder = tmp_path_factory.mktemp("levels")
    return {level: plan_trace(folder, "rover/obstacles", level) for level in LEVELS}


def test_the_schema_is_a_valid_draft_2020_12_schema() -> None:
    Draft202012Validator.check_schema(trace_schema())


def test_the_schema_describes_every_field_of_every_event() -> None:
    definitions = trace_schema()["$defs"]
    assert set(trace_schema()["properties"]["event"]["enum"]) == set(EVENTS)
    for kind, cls in EVENTS.items():
        definition = definitions[kind]
        names = {"event", *(f.name for f in fields(cls))}
        assert set(definition["properties"]) == names, kind
        assert set(definition["required"]) == names, kind
        assert definition["additionalProperties"] is False, kind


def test_the_schema_version_is_the_one_outputs_carry() -> None:
    started = trace_schema()["$defs"]["run_started"]["properties"]
    assert SCHEMA_VERSION == 3
    assert started["schema_version"]["enum"] == [1, 2, 3]  # earlier ones are read
    assert trace_schema()["$id"] == f"urn:pugu:trace-schema:{SCHEMA_VERSION}"
    assert f"Version {SCHEMA_VERSION} " in trace_schema()["description"]


@pytest.mark.parametrize("level", LEVELS)
def test_traces_of_every_level_validate(obstacles: dict[str, Path], level: str) -> None:
    path = obstacles[level]
    assert list(check_trace_file(path)) == []


def test_trace_levels_keep_what_they_promise(obstacles: dict[str, Path]) -> None:
    kinds = {
        level: [e["event"] for e in events_of(obstacles[level])] for level in LEVELS
    }
    assert "state" not in kinds["plan"] and "simulation" not in kinds["plan"]
    assert "state" not in kinds["sim"] and "simulation" in kinds["sim"]
    assert "state" in kinds["all"]
    planner = [k for k in kinds["all"] if k not in ("state", "simulation")]
    assert kinds["plan"] == planner
    assert [k for k in kinds["all"] if k != "state"] == kinds["sim"]


def test_a_plan_level_trace_is_small(obstacles: dict[str, Path]) -> None:
    small = obstacles["plan"].stat().st_size
    full = obstacles["all"].stat().st_size
    assert small * 50 < full


def test_run_started_carries_versions_inputs_and_settings(
    obstacles: dict[str, Path],
) -> None:
    first = events_of(obstacles["plan"])[0]
    assert first["event"] == "run_started"
    assert first["schema_version"] == SCHEMA_VERSION
    assert first["pugu_version"] == __version__
    assert first["trace_level"] == "plan"
    assert [i["file"] for i in first["inputs"]] == ["rover.pug", "obstacles.pug"]
    assert all(len(i["sha256"]) == 64 for i in first["inputs"])
    assert first["settings"]["max_motion_plans"] == 8
    assert first["settings"]["parameters"]["avoid-gain"] == 90.0


def test_run_finished_names_the_limit_that_stopped_the_search(tmp_path: Path) -> None:
    path = plan_trace(tmp_path, "rover/selection", "plan", "--set", "node-limit=3")
    last = events_of(path)[-1]
    assert last["status"] == "limit_reached" and last["stats"]["limit"] == "node-limit"


def test_every_event_reads_back_as_the_same_event(obstacles: dict[str, Path]) -> None:
    for data in events_of(obstacles["all"]):
        assert as_json(event_from_json(data).to_json()) == data


def test_the_list_tracer_filters_by_level() -> None:
    state = StateSimulated(
        simulation=0,
        step=0,
        beliefs=(),
        active=(),
        controls=(),
        changes=(),
        utilities=(),
    )
    summary = SimulationFinished(
        simulation=0,
        intentions=("(move-to R1 O1)",),
        target="(robot-at ^id (R1 O1))",
        steps=1,
        ending="satisfied",
        utility=0.0,
        average_utility=0.0,
        negative_utility=(),
    )
    done = RunFinished(status="solved", stats={})
    tracer = ListTracer(TraceLevel.SIM)
    for event in (state, summary, done):
        tracer.emit(event)
    assert tracer.events == [summary, done]


BAD_EVENTS = [
    ({"event": "task-node"}, "is not one of"),
    ({"event": "run_finished", "status": "solved"}, "'stats' is a required property"),
    (
        {"event": "run_finished", "status": "solved", "stats": {}, "extra": 1},
        "run_finished event: Additional properties are not allowed",
    ),
    ([], "is not of type 'object'"),
]


@pytest.mark.parametrize(("data", "words"), BAD_EVENTS)
def test_invalid_events_are_described(data: object, words: str) -> None:
    problem = check_event(data)
    assert problem is not None and words in problem


def test_a_wrong_nested_field_is_named() -> None:
    node = as_json(
        TaskNode(
            node=1,
            parent=None,
            role="top",
            status="expanded",
            goals=("(robot-at ^id (R1 O1))",),
            unsatisfied=(),
            intention=None,
            goal=None,
            conditions=(),
            unmet=(),
            reason=None,
        ).to_json()
    )
    assert check_event(node) is None
    node["goals"] = ["(robot-at ^id (R1 O1))", 3]
    assert (
        check_event(node) == "task_node event field goals[1]: 3 is not of type 'string'"
    )


def test_check_trace_file_gives_line_numbers(tmp_path: Path) -> None:
    path = tmp_path / "broken.txt"
    path.write_text('{"event": "ranking", "plans": []}\nnot json\n{"event": 1}\n')
    problems = list(check_trace_file(path))
    assert [n for n, _ in problems] == [2, 3]
    assert problems[0][1].startswith("not a JSON object")


def test_source_summary_groups_negative_utility_by_belief_and_motive() -> None:
    events = [
        {"step": 7, "motive": "approaching", "belief": "(b)", "value": -20.0},
        {"step": 5, "motive": "approaching", "belief": "(a)", "value": -20.0},
        {"step": 6, "motive": "approaching", "belief": "(a)", "value": -10.0},
        {"step": 9, "motive": "robot-at", "belief": "(c)", "value": 10.0},
    ]
    assert source_summary(events) == (
        {
            "belief": "(a)",
            "motive": "approaching",
            "first_step": 5,
            "utility": -30.0,
            "states": 2,
        },
        {
            "belief": "(b)",
            "motive": "approaching",
            "first_step": 7,
            "utility": -20.0,
            "states": 1,
        },
    )


COMMANDS = [
    ["infer", "rover/obstacles"],
    ["simulate", "rover/navigation", "--intention", "(turn-to-oblique R1 O1)"],
    ["plan", "rover/navigation"],
]


@pytest.mark.parametrize("args", COMMANDS, ids=lambda a: a[0])
def test_every_json_output_carries_versions_inputs_and_settings(
    capsys: pytest.CaptureFixture[str], args: list[str]
) -> None:
    assert main([*args, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["schema_version"] == SCHEMA_VERSION
    assert data["pugu_version"] == __version__
    assert [len(i["sha256"]) for i in data["inputs"]] == [64, 64]
    assert data["settings"]["step_limit"] == 500
    assert "parameters" in data["settings"]


def test_a_bad_trace_level_is_a_usage_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(
        [
            "plan",
            "rover/navigation",
            "--trace",
            str(tmp_path / "t.jsonl"),
            "--trace-level",
            "some",
        ]
    )
    assert code == 2
    assert "--trace-level" in capsys.readouterr().err


def test_the_ranking_says_what_holds_at_each_plans_end(
    obstacles: dict[str, Path],
) -> None:
    (ranking,) = [e for e in events_of(obstacles["plan"]) if e["event"] == "ranking"]
    (plan,) = ranking["plans"]
    assert plan["goals_held"] == ["(robot-at ^id (R1 O3))"]
    assert (plan["goals_unmet"], plan["goals_undone"]) == ([], [])
    assert plan["negative_states"] == 0


def ranked_plan(**more: object) -> dict[str, Any]:
    plan: dict[str, Any] = {
        "rank": 1,
        "complete": False,
        "average_utility": 0.8,
        "utility": 8.0,
        "steps": 10,
        "motion_plans": [["(go R1 P1)"], ["(go R1 P2)"]],
        "motion_details": [],
    }
    plan.update(more)
    return {"event": "ranking", "plans": [plan]}


def test_version_2_fields_of_a_ranked_plan_are_checked() -> None:
    outcome = {
        "goals_held": ["(at ^id (R1 P2))"],
        "goals_unmet": ["(at ^id (R1 P1))"],
        "goals_undone": ["(at ^id (R1 P1))"],
        "negative_states": 2,
    }
    assert check_event(ranked_plan(**outcome)) is None
    assert check_event(ranked_plan()) is None  # a version-1 ranking
    problem = check_event(ranked_plan(**{**outcome, "negative_states": -1}))
    assert problem is not None and "plans[0].negative_states" in problem
    problem = check_event(ranked_plan(goals_undone="(at ^id (R1 P1))"))
    assert problem is not None and "plans[0].goals_undone" in problem


def test_the_forward_role_and_status_are_valid() -> None:
    node = as_json(
        TaskNode(
            node=2,
            parent=1,
            role="forward",
            status="forward",
            goals=("(robot-at ^id (R1 O1))",),
            unsatisfied=(),
            intention=None,
            goal=None,
            conditions=(),
            unmet=(),
            reason="means-ends analysis found no complete plan",
        ).to_json()
    )
    assert check_event(node) is None
    assert check_event({**node, "role": "sideways"}) is not None


@pytest.mark.parametrize(
    ("version", "valid"), [(1, True), (2, True), (3, True), (4, False)]
)
def test_run_started_of_each_readable_version_is_valid(
    obstacles: dict[str, Path], version: int, valid: bool
) -> None:
    first = {**events_of(obstacles["plan"])[0], "schema_version": version}
    assert (check_event(first) is None) is valid
