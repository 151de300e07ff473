"""``pugu explain``: answers from a trace alone, narrowed answers, bad traces."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from helpers import expected_text

from pugu.cli import main
from pugu.cli.options import SCHEMA_VERSION
from pugu.domains import DOMAINS_DIR
from pugu.explain.about import canonical
from pugu.explain.answers import explain
from pugu.explain.reading import read_trace
from pugu.settings import SETTINGS
from pugu.trace.schema import check_trace_file

ROVER = DOMAINS_DIR / "rover" / "rover.pug"
DEEPENING = ("--set", f"utility-guided={SETTINGS['utility-guided'].high:g}")
"""The utility-guided search that deepens the motion-plan budget in passes."""
PAPER = ("--set", "utility-guided=0")
"""The paper's single depth-first search."""
SEARCHES = pytest.mark.parametrize(
    "search", [(), DEEPENING], ids=["default search", "deepening search"]
)
"""A test run on the default search and on the one in passes (the same when
the default deepens)."""


class Traces:
    """Plan traces made once per module, each checked against the schema."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.made: dict[tuple[str, ...], Path] = {}

    def __call__(self, scenario: str, *args: str, level: str = "plan") -> Path:
        key = (scenario, level, *args)
        if key not in self.made:
            path = self.folder / f"trace-{len(self.made)}.jsonl"
            main(
                ["plan", scenario, "--trace", str(path), "--trace-level", level, *args]
            )
            assert list(check_trace_file(path)) == []
            self.made[key] = path
        return self.made[key]

    def scenario(self, name: str, percepts: str, goals: str) -> str:
        """A rover problem file with these percepts and goals."""
        path = self.folder / f"{name}.pug"
        path.write_text(
            f'(scenario {name} :knowledge ("{ROVER}")\n'
            f" :percepts ((robot ^id R1 ^radius 0.15) {percepts})\n"
            " :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))\n"
            f" :goals ({goals}))\n",
            encoding="utf-8",
        )
        return str(path)


@pytest.fixture(scope="module")
def traces(tmp_path_factory: pytest.TempPathFactory) -> Traces:
    return Traces(tmp_path_factory.mktemp("traces"))


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """``pugu explain ARGS``: exit code, stdout, stderr (earlier output dropped)."""
    capsys.readouterr()
    code = main(["explain", *args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def run_json(capsys: pytest.CaptureFixture[str], *args: str) -> dict[str, Any]:
    code, out, err = run(capsys, *args, "--json")
    assert code == 0, err
    data: dict[str, Any] = json.loads(out)
    return data


def line_with(text: str, *words: str) -> str:
    """The one line of `text` that holds every word."""
    lines = [line for line in text.splitlines() if all(w in line for w in words)]
    assert len(lines) == 1, (words, lines)
    return lines[0]


def top_node(data: dict[str, Any]) -> int:
    """The one top node of an explanation (the last pass's, for utility-guided)."""
    (top,) = [n["node"] for n in data["nodes"] if n["parent"] is None]
    return int(top)


def node_of(
    data: dict[str, Any], role: str, parent: int, intention: str
) -> dict[str, Any]:
    """The one node of that role and parent that exists for that intention."""
    found: list[dict[str, Any]] = [
        n
        for n in data["nodes"]
        if (n["role"], n["parent"], n["for_intention"]) == (role, parent, intention)
    ]
    (node,) = found
    return node


def trace_events(trace: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in trace.read_text().splitlines()]


def budget_text(count: int) -> str:
    return f"at most {count} motion plan{'' if count == 1 else 's'}"


# The obstacle scenario: (move-to R1 O3) alone collides with O1 from step 5.


def test_obstacle_explanation_names_the_collision_and_its_step(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, str(traces("rover/obstacles")))
    assert code == 0
    why = line_with(out, "(avoid-on-left R1 O1) was added")
    assert "to repair the negative utility of (approaching ^id (R1 O1))" in why
    assert "from step 5" in why and "in the run of (move-to R1 O3)" in why
    rejected = line_with(out, "rejected (avoid-on-right R1 O1)")
    assert "average utility -5.7143 (utility -40 over 7 states)" in rejected
    assert "did not reach the target (no_change)" in rejected
    chosen = line_with(out, "chosen   (avoid-on-left R1 O1)")
    assert "-2.0000" in chosen and "reached the target" in chosen
    o2 = line_with(out, "(avoid-on-right R1 O2) was added")
    assert "(approaching ^id (R1 O2))" in o2 and "from step 17" in o2
    assert "no negative utility remains" in out


def test_obstacle_explanation_as_json(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    data = run_json(capsys, str(traces("rover/obstacles")))
    assert data["schema_version"] == SCHEMA_VERSION and data["status"] == "solved"
    assert [i["file"] for i in data["inputs"]] == ["rover.pug", "obstacles.pug"]
    assert data["settings"]["repair_depth"] == 2
    (search,) = data["searches"]
    repairs = {r["number"]: r for r in search["repairs"]}
    added = {a["intention"]: repairs[a["repair"]] for a in search["additions"]}
    left = added["(avoid-on-left R1 O1)"]
    assert left["source"] == "(approaching ^id (R1 O1))"
    assert left["source_step"] == 5
    assert [
        (a["added"], a["reached_target"], a["chosen"]) for a in left["alternatives"]
    ] == [
        (["(avoid-on-left R1 O1)"], True, True),
        (["(avoid-on-right R1 O1)"], False, False),
    ]
    assert left["alternatives"][1]["average_utility"] == pytest.approx(-40 / 7)
    assert added["(avoid-on-right R1 O2)"]["source_step"] == 17
    (plan,) = data["plans"]
    assert plan["positive_utility"] == 10.0 and plan["negative_utility"] == 0.0
    assert plan["motions"][0]["motives"] == ["robot-at"]
    assert data["failures"] == []


def test_a_plan_level_trace_explains_as_much_as_a_full_one(traces: Traces) -> None:
    for name, *args in (
        ("rover/obstacles",),
        ("rover/selection",),
        ("rover/selection", *DEEPENING),
    ):
        small = explain(read_trace(traces(name, *args, level="plan")))
        full = explain(read_trace(traces(name, *args, level="sim")))
        assert small.passes == full.passes
        assert small.plans == full.plans
        assert small.searches == full.searches
        assert small.nodes == full.nodes
        assert small.comparisons == full.comparisons


# Plan selection: two plans, six motion plans each, down and right subproblems.


def test_selection_says_why_the_top_plan_wins(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, str(traces("rover/selection")))
    assert code == 0
    assert (
        "plan 1 ranks above plan 2: higher average utility (0.1307 against 0.0837)"
        in out
    )
    assert "utility 20 over 153 states" in out and "utility 20 over 239 states" in out
    assert "+20 achieving (sensor-at ^id (S1 O1)) (sensor-at ^id (S2 O2))" in out
    assert "(achievement motives: sensor-at)" in out


@SEARCHES
def test_selection_says_why_each_subproblem_exists(
    traces: Traces, capsys: pytest.CaptureFixture[str], search: tuple[str, ...]
) -> None:
    data = run_json(capsys, str(traces("rover/selection", *search)))
    top = top_node(data)
    nodes = {n["node"]: n for n in data["nodes"]}
    down = node_of(data, "down", top, "(deposit R1 S1 O1)")
    assert down["cause"] == ["(robot-at ^id (R1 O1))"]
    right = node_of(data, "right", top, "(deposit R1 S1 O1)")
    assert right["cause"] == ["(sensor-at ^id (S2 O2))"]
    first = nodes[top]["candidates"][0]
    assert (first["intention"], first["goal"]) == (
        "(deposit R1 S1 O1)",
        "(sensor-at ^id (S1 O1))",
    )
    assert first["down"] == [down["node"]] and first["right"] == [right["node"]]
    assert all(n["succeeded"] for n in data["nodes"])
    _, out, _ = run(capsys, str(traces("rover/selection", *search)))
    assert (
        "exists because (deposit R1 S1 O1) needs (robot-at ^id (R1 O1)), which does "
        "not hold" in out
    )
    assert "exists because (sensor-at ^id (S2 O2)) still unmet after" in out


# Utility-guided search deepens the motion-plan budget, one pass a budget.


def test_utility_guided_search_names_its_passes_and_shows_the_last(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = traces("rover/selection", *DEEPENING)
    data = run_json(capsys, str(trace))
    count = len(data["passes"])
    assert count > 1
    assert data["passes"] == [
        f"pass {k}: {budget_text(k)}" for k in range(1, count + 1)
    ]
    # no plan of the ranking has more motion plans than the last pass allowed
    assert max(len(p["motions"]) for p in data["plans"]) <= count
    _, out, _ = run(capsys, str(trace))
    assert (
        f"  utility-guided search: {count} passes, deepening the motion-plan budget "
        f"from 1 to {count}; the last pass is shown"
    ) in out.splitlines()
    # the nodes shown are those from the last pass's top node on
    events = [e for e in trace_events(trace) if e["event"] == "task_node"]
    passes = [e for e in events if e["status"] == "pass"]
    assert [e["reason"] for e in passes] == data["passes"]
    last = passes[-1]["node"]
    assert top_node(data) == last
    assert [n["node"] for n in data["nodes"]] == sorted(
        {e["node"] for e in events if e["node"] >= last}
    )
    shown = [int(x.split()[1]) for x in out.splitlines() if x.startswith("  node ")]
    assert shown == [n["node"] for n in data["nodes"]]
    # forward-chaining steps shown are this pass's, under its top node
    steps = [n for n in data["nodes"] if n["role"] == "forward"]
    assert all(n["parent"] == last for n in steps)
    (top,) = [n for n in data["nodes"] if n["node"] == last]
    assert len(top["forward"]) <= 1
    # the top plan's motion plans are matched to the searches of the last pass
    cited = {m for n in data["nodes"] for c in n["candidates"] for m in c["motions"]}
    assert {m["search"] for m in data["plans"][0]["motions"]} <= cited
    for motion in data["plans"][0]["motions"]:
        assert f"Motion plan {motion['search']}: " in out


def test_a_paper_mode_trace_has_no_passes(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = traces("rover/selection", *PAPER)
    data = run_json(capsys, str(trace))
    assert data["passes"] == []
    assert top_node(data) == 1  # one search: every node is shown
    events = [e for e in trace_events(trace) if e["event"] == "task_node"]
    assert len(data["nodes"]) == len({e["node"] for e in events})
    _, out, _ = run(capsys, str(trace))
    assert "utility-guided search" not in out and "last pass" not in out


# Runs without a complete plan say why.


def test_an_unsolvable_goal_is_named_with_its_reason(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    path = traces.scenario(
        "stuck",
        "(object ^id O1 ^type target ^distance 3.0 ^angle 10.0 ^radius 0.4)",
        "(robot-grasping ^id (R1 S9))",
    )
    trace = traces(path)
    code, out, _ = run(capsys, str(trace))
    assert code == 0
    assert "Why there is no plan" in out
    assert "no skill could be retrieved for (robot-grasping ^id (R1 S9))" in out
    data = run_json(capsys, str(trace))
    assert data["status"] == "no_plan" and data["plans"] == []
    (failure,) = data["failures"]
    assert (failure["kind"], failure["beliefs"]) == (
        "no_skill",
        ["(robot-grasping ^id (R1 S9))"],
    )


def test_a_motion_plan_that_never_reaches_its_target_is_the_reason(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = traces("rover/obstacles", "--set", "step-limit=10")
    data = run_json(capsys, str(trace))
    (failure,) = data["failures"]
    assert failure["kind"] == "motion" and failure["intention"] == "(move-to R1 O3)"
    assert "did not reach target" in failure["detail"]
    _, out, _ = run(capsys, str(trace))
    assert "Motion plan 1: (move-to R1 O3)" in out
    assert "none reached the target, which an improvement must" in out


@SEARCHES
def test_the_motion_plan_limit_explains_a_partial_plan(
    traces: Traces, capsys: pytest.CaptureFixture[str], search: tuple[str, ...]
) -> None:
    trace = traces("rover/selection", *search, "--set", "max-motion-plans=4")
    code, out, _ = run(capsys, str(trace))
    assert code == 0 and "Why no plan achieves every goal" in out
    assert "motion-plan limit: it would need more than 4 motion plans" in out
    data = run_json(capsys, str(trace))
    kinds = {f["kind"] for f in data["failures"]}
    assert kinds == {"condition", "motion_limit"}
    if not search:
        assert data["passes"] == []
        return
    # the search deepened the budget up to the limit: the failures are the
    # last pass's, the one that allowed 4 motion plans
    assert data["passes"] == [f"pass {k}: {budget_text(k)}" for k in range(1, 5)]
    assert "deepening the motion-plan budget from 1 to 4" in out
    top = top_node(data)
    assert all(f["node"] is None or f["node"] >= top for f in data["failures"])


def test_a_search_stopped_in_a_pass_names_that_pass_budget(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    # the node limit stops the second pass, which allowed 2 motion plans
    trace = traces("rover/selection", *DEEPENING, "--set", "node-limit=12")
    data = run_json(capsys, str(trace))
    budget = len(data["passes"])
    most = data["settings"]["max_motion_plans"]
    assert 1 < budget < most
    assert data["passes"][-1] == f"pass {budget}: {budget_text(budget)}"
    assert "motion_limit" in {f["kind"] for f in data["failures"]}
    _, out, _ = run(capsys, str(trace))
    assert "the search stopped at the node-limit after 12 nodes" in out
    assert f"it would need more than {budget} motion plans" in out
    assert f"more than {most} motion plans" not in out


def test_a_node_limit_is_named(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = traces("rover/selection", "--set", "node-limit=3")
    code, out, _ = run(capsys, str(trace))
    assert code == 0
    assert "the search stopped at the node-limit after 3 nodes" in out


# The two-step search: greedy repair alone leaves a collision here.

PAIR_LAYOUT = (
    "(object ^id O1 ^type obstacle ^distance 2.220090088262186 "
    "^angle -10.905022045234448 ^radius 0.31) "
    "(object ^id O2 ^type obstacle ^distance 3.448361929960369 "
    "^angle 3.9909130984297803 ^radius 0.33) "
    "(object ^id O3 ^type obstacle ^distance 5.14339382120405 "
    "^angle -5.466735614165521 ^radius 0.31) "
    "(object ^id O4 ^type target ^distance 7.77031530891765 "
    "^angle 0.5161642297648366 ^radius 0.4)"
)


def test_intentions_the_two_step_search_chose_are_credited_to_it(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    path = traces.scenario("pair", PAIR_LAYOUT, "(robot-at ^id (R1 O4))")
    data = run_json(capsys, str(traces(path)))
    (search,) = data["searches"]
    assert search["intentions"] == [
        "(move-to R1 O4)",
        "(avoid-on-left R1 O1)",
        "(avoid-on-left R1 O2)",
    ]
    repairs = {r["number"]: r for r in search["repairs"]}
    credited = {repairs[a["repair"]]["two_step"] for a in search["additions"]}
    assert credited == {True}
    greedy = [r for r in search["repairs"] if not r["two_step"]]
    assert any(any(a["chosen"] for a in r["alternatives"]) for r in greedy)
    _, out, _ = run(capsys, str(traces(path)))
    assert (
        "(avoid-on-left R1 O1) and (avoid-on-left R1 O2) were added by the two-step "
        "search" in out
    )
    assert "and later replaced by the set the two-step search chose" in out


def test_the_two_step_search_does_not_list_its_base_as_rejected(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    # The greedy result the two-step search starts from is its base, chosen
    # by the greedy attempt before it: listing it again as "rejected" read as
    # a contradiction (issue 24). The JSON keeps every set scored.
    path = traces.scenario("pair", PAIR_LAYOUT, "(robot-at ^id (R1 O4))")
    _, out, _ = run(capsys, str(traces(path)))
    two_step = out.split("were added by the two-step search")[1].split("\n  no ")[0]
    assert "chosen   (avoid-on-left R1 O1) (avoid-on-left R1 O2):" in two_step
    assert "rejected (avoid-on-left R1 O2):" not in two_step
    assert two_step.count("rejected") == 7
    data = run_json(capsys, str(traces(path)))
    (search,) = data["searches"]
    (repair,) = [r for r in search["repairs"] if r["two_step"]]
    assert repair["base"] in [a["intentions"] for a in repair["alternatives"]]
    assert len(repair["alternatives"]) == 9


def test_one_state_is_singular(
    traces: Traces, capsys: pytest.CaptureFixture[str], update_golden: bool
) -> None:
    trace = traces.folder / "one-state.jsonl"
    intention = "(turn-to-oblique R1 O3)"  # it holds at the start: one state
    args = ["rover/obstacles", "--intention", intention, "--trace", str(trace)]
    assert main(["simulate", *args]) == 0
    _, out, _ = run(capsys, str(trace))
    body = out.split("\n", 2)[2]  # after the trace's name and input hashes
    assert body == expected_text(__file__, "explain-one-state", body, update_golden)
    assert "after 1 state (target" in body
    assert "1 states" not in body


# --why narrows the answers to one structure.


def test_why_answers_about_one_intention(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = str(traces("rover/obstacles"))
    code, out, _ = run(capsys, trace, "--why", "( avoid-on-left  R1 O1 )")
    assert code == 0
    assert "about (avoid-on-left R1 O1)" in out
    assert "(avoid-on-left R1 O1) was added" in out
    assert "(avoid-on-right R1 O2) was added" not in out
    data = run_json(capsys, trace, "--why", "avoid-on-left R1 O1")
    assert data["subject"] == "(avoid-on-left R1 O1)"
    assert [a["intention"] for a in data["searches"][0]["additions"]] == [
        "(avoid-on-left R1 O1)"
    ]


@SEARCHES
def test_why_answers_about_a_belief(
    traces: Traces, capsys: pytest.CaptureFixture[str], search: tuple[str, ...]
) -> None:
    trace = str(traces("rover/selection", *search))
    full = run_json(capsys, trace)
    top = top_node(full)
    right = node_of(full, "right", top, "(deposit R1 S1 O1)")["node"]
    under_top = node_of(full, "down", top, "(deposit R1 S2 O2)")["node"]
    under_right = node_of(full, "down", right, "(deposit R1 S2 O2)")["node"]
    data = run_json(capsys, trace, "--why", "(robot-at ^id (R1 O2))")
    nodes = {n["node"]: n for n in data["nodes"]}
    # top and right: deposit R1 S2 O2 needs it; the down nodes have it as a goal
    assert set(nodes) == {top, right, under_top, under_right}
    assert [c["intention"] for c in nodes[top]["candidates"]] == ["(deposit R1 S2 O2)"]
    assert nodes[under_right]["cause"] == ["(robot-at ^id (R1 O2))"]
    assert {s["target"] for s in data["searches"]} == {"(robot-at ^id (R1 O2))"}
    # the motion searches kept are those of the last pass, whose nodes are shown
    cited = {m for n in full["nodes"] for c in n["candidates"] for m in c["motions"]}
    assert {s["number"] for s in data["searches"]} <= cited


def test_why_about_something_the_trace_lacks_exits_1(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = str(traces("rover/obstacles"))
    code, out, err = run(capsys, trace, "--why", "(grasp R1 S1)")
    assert code == 1 and out == ""
    assert "the trace holds nothing about (grasp R1 S1)" in err


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("(avoid-on-left R1 O1)", "(avoid-on-left R1 O1)"),
        ("  avoid-on-left   R1 O1 ", "(avoid-on-left R1 O1)"),
        ("( approaching ^id ( R1 O1 ) )", "(approaching ^id (R1 O1))"),
        ("(not (approaching ^id (R1 O1)))", "(not (approaching ^id (R1 O1)))"),
    ],
)
def test_structures_are_compared_in_canonical_spacing(text: str, expected: str) -> None:
    assert canonical(text) == expected


# Traces cut off, and traces that are not traces.


def test_a_trace_without_run_finished_is_incomplete(
    tmp_path: Path, traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    full = traces("rover/obstacles")
    lines = full.read_text().splitlines(keepends=True)
    cut = tmp_path / "running.jsonl"
    cut.write_text("".join(lines[:-1]))
    code, out, _ = run(capsys, str(cut))
    assert code == 0
    assert "pugu plan, incomplete" in out and "incomplete trace" in out
    data = run_json(capsys, str(cut))
    assert data["complete"] is False and data["status"] is None
    assert data["failures"] == []


def test_a_last_line_cut_in_the_middle_is_dropped(
    tmp_path: Path, traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    full = traces("rover/obstacles")
    text = full.read_text()
    cut = tmp_path / "killed.jsonl.part"
    cut.write_text(text[: text.rindex('{"event": "ranking"') + 20])
    data = run_json(capsys, str(cut))
    assert data["cut"] is True and data["complete"] is False
    assert data["plans"] == [] and len(data["searches"]) == 1


def test_a_simulate_trace_is_summarised(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = tmp_path / "sim.jsonl"
    args = ["simulate", "rover/obstacles", "--intention", "(move-to R1 O3)"]
    main([*args, "--trace", str(trace), "--trace-level", "sim"])
    capsys.readouterr()
    code, out, _ = run(capsys, str(trace))
    assert code == 0
    assert "Simulation 1: (move-to R1 O3)" in out
    assert "(approaching ^id (R1 O1)) from step 5" in out


def test_explain_output_is_deterministic(
    traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = str(traces("rover/selection"))
    assert run(capsys, trace, "--json") == run(capsys, trace, "--json")


def write_lines(folder: Path, *lines: str) -> Path:
    """A broken trace, named so the schema check on test traces skips it."""
    path = folder / "broken.trace"
    path.write_text("".join(line + "\n" for line in lines))
    return path


def started(traces: Traces) -> str:
    """A valid run_started line."""
    trace = traces("rover/navigation")
    return trace.read_text().splitlines()[0]


FINISHED = '{"event": "run_finished", "status": "solved", "stats": {}}'


@pytest.mark.parametrize(
    ("lines", "message"),
    [
        ([], "broken.trace:1: empty trace: expected a run_started event"),
        ([FINISHED], "broken.trace:1: expected run_started, found run_finished"),
        (["START", "{oops", FINISHED], "broken.trace:2: not a JSON object"),
        (
            ["START", '{"event": "task_node", "node": 1}'],
            "broken.trace:2: task_node event: 'parent' is a required property",
        ),
        (["START", FINISHED, FINISHED], "broken.trace:3: run_finished event after"),
        (["START", "START"], "broken.trace:2: a second run_started event"),
        (["START", "", FINISHED], "broken.trace:2: not a JSON object"),
    ],
)
def test_a_bad_trace_is_a_located_error(
    tmp_path: Path,
    traces: Traces,
    capsys: pytest.CaptureFixture[str],
    lines: list[str],
    message: str,
) -> None:
    start = started(traces)
    path = write_lines(
        tmp_path, *(start if line == "START" else line for line in lines)
    )
    code, out, err = run(capsys, str(path))
    assert code == 2 and out == ""
    assert message in err and "Traceback" not in err
    assert err.startswith(str(path))


def test_a_newer_schema_version_is_refused(
    tmp_path: Path, traces: Traces, capsys: pytest.CaptureFixture[str]
) -> None:
    start = json.loads(started(traces))
    start["schema_version"] = 99
    path = write_lines(tmp_path, json.dumps(start))
    code, _, err = run(capsys, str(path))
    assert code == 2
    assert "trace schema version 99: this pugu reads versions 1, 2, 3" in err


@pytest.mark.parametrize("kind", ["missing", "folder", "binary"])
def test_an_unreadable_trace_is_a_located_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], kind: str
) -> None:
    path = tmp_path / "thing.trace"
    if kind == "folder":
        path.mkdir()
    elif kind == "binary":
        path.write_bytes(b"\xff\xfe\x00\n")
    code, out, err = run(capsys, str(path))
    assert code == 2 and out == ""
    assert err.startswith(str(path)) and "Traceback" not in err
