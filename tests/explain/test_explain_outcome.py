"""``pugu explain`` on what holds at a plan's end (issue 19), and on old traces.

A goal a motion plan achieved and a later one undid is not counted as
achieved; explain says so, and says how many states of a plan had negative
utility. A trace of schema version 1 (without those fields) is explained
as before. The undoing is shown on a line world written here: a robot that
must be at two places at once, where being left of 0 costs 1 a state.
"""

from __future__ import annotations

import json
from dataclasses import replace
from functools import partial
from pathlib import Path
from typing import Any

import pytest
from helpers import TWO_PLACES

from pugu.cli import main
from pugu.cli.options import SCHEMA_VERSION
from pugu.explain.answers import explain
from pugu.explain.reading import Trace
from pugu.explain.render import explanation_json, render_lines
from pugu.explain.tasks import task_nodes
from pugu.trace.events import RunFinished, RunStarted, TaskNode

AT_P1 = "(at ^id (R1 P1))"
AT_P2 = "(at ^id (R1 P2))"
NEW_FIELDS = ("goals_held", "goals_unmet", "goals_undone", "negative_states")


def traced(folder: Path, *args: str) -> Path:
    """A plan-level trace of ``pugu plan ARGS``."""
    path = folder / "plan.jsonl"
    code = main(["plan", *args, "--trace", str(path), "--trace-level", "plan"])
    assert code in (0, 1)
    return path


def two_places(folder: Path) -> Path:
    path = folder / "two-places.pug"
    path.write_text(TWO_PLACES, encoding="utf-8")
    return traced(folder, str(path))


def explained(capsys: pytest.CaptureFixture[str], trace: Path) -> str:
    capsys.readouterr()
    assert main(["explain", str(trace)]) == 0
    return capsys.readouterr().out


def explained_json(capsys: pytest.CaptureFixture[str], trace: Path) -> dict[str, Any]:
    capsys.readouterr()
    assert main(["explain", str(trace), "--json"]) == 0
    data: dict[str, Any] = json.loads(capsys.readouterr().out)
    return data


def plan_block(out: str, rank: int) -> list[str]:
    """The lines explain prints about the plan of that rank."""
    lines = out.splitlines()
    start = next(i for i, x in enumerate(lines) if x.startswith(f"  plan {rank}: "))
    block = [lines[start]]
    for line in lines[start + 1 :]:
        if not line.startswith("    "):
            break
        block.append(line)
    return block


def undoing(trace: Path) -> dict[str, Any]:
    """The best-ranked plan of the trace that undoes a goal, as ranked."""
    events = [json.loads(line) for line in trace.read_text().splitlines()]
    (ranking,) = [e for e in events if e["event"] == "ranking"]
    plan: dict[str, Any] = next(p for p in ranking["plans"] if p["goals_undone"])
    # the robot ends at its last place, having been at the other one before
    last = plan["motion_details"][-1]["target"]
    (other,) = {AT_P1, AT_P2} - {last}
    assert (plan["goals_held"], plan["goals_unmet"]) == ([last], [other])
    assert plan["goals_undone"] == [other]
    return plan


def as_version_1(trace: Path, folder: Path) -> Path:
    """The trace as pugu wrote it before schema version 2."""
    lines = []
    for line in trace.read_text().splitlines():
        event = json.loads(line)
        if event["event"] == "run_started":
            event["schema_version"] = 1
        if event["event"] == "ranking":
            for plan in event["plans"]:
                for name in NEW_FIELDS:
                    del plan[name]
        if event["event"] == "task_node" and (
            "forward" in (event["role"], event["status"]) or event["status"] == "pass"
        ):
            continue  # version 1 had no forward-chaining fallback and no passes
        lines.append(json.dumps(event, sort_keys=True))
    path = folder / "version-1.jsonl"  # checked against the schema (conftest)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_a_goal_achieved_and_then_undone_is_not_counted_as_achieved(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = two_places(tmp_path)
    plan = undoing(trace)
    (last,), (other,) = plan["goals_held"], plan["goals_undone"]
    by = [
        str(n)
        for n, m in enumerate(plan["motion_details"], 1)
        if other in [a["goal"] for a in m["achieved"]]
    ]
    block = plan_block(explained(capsys, trace), plan["rank"])
    assert "leaves goals unachieved" in block[0]
    assert block[1].startswith(f"    +{plan['utility'] + plan['negative_states']:g} ")
    assert block[1].endswith(
        f" achieving {last}, and {other}, later undone (achievement motives: at)"
    )
    assert f"    top-level goals that hold at its end: {last}" in block
    assert f"    goals unmet at its end: {other}" in block
    assert (
        f"    {other} was achieved by motion plan {', '.join(by)} and later undone: "
        "it does not hold at its end, so it is not counted as achieved"
    ) in block
    negative = plan["negative_states"]
    assert negative > 0  # every plan that goes to P2 passes left of 0
    assert f"    its trajectory has {negative} states with negative utility" in block
    assert f"    -{negative} from motive below" in block


def test_explain_json_carries_the_goals_held_and_undone(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = two_places(tmp_path)
    ranked = undoing(trace)
    data = explained_json(capsys, trace)
    (plan,) = [p for p in data["plans"] if p["rank"] == ranked["rank"]]
    for name in NEW_FIELDS:
        assert plan[name] == ranked[name]
    assert plan["achieved"] == ranked["goals_held"]
    achieved = {g for m in plan["motions"] for g in m["achieved"]}
    assert achieved == {AT_P1, AT_P2}  # what the motion plans achieved on the way


def test_a_version_1_trace_still_explains_as_before(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = two_places(tmp_path)
    ranked = undoing(trace)
    old = as_version_1(trace, tmp_path)
    out = explained(capsys, old)
    block = plan_block(out, ranked["rank"])
    # version 1 does not say what holds at the end: every goal a motion plan
    # achieved counts, as it did before version 2
    goals = [a["goal"] for m in ranked["motion_details"] for a in m["achieved"]]
    assert block[1].endswith(f" achieving {' '.join(goals)} (achievement motives: at)")
    assert not any("hold at its end" in line for line in block)
    assert "later undone" not in out and "with negative utility" not in out
    data = explained_json(capsys, old)
    (plan,) = [p for p in data["plans"] if p["rank"] == ranked["rank"]]
    assert all(plan[name] is None for name in NEW_FIELDS)
    assert plan["achieved"] == list(dict.fromkeys(goals))


def test_a_version_1_trace_of_a_shipped_scenario_explains(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = traced(tmp_path, "rover/obstacles")
    new = explained(capsys, trace)
    old = explained(capsys, as_version_1(trace, tmp_path))
    added = "    top-level goals that hold at its end: (robot-at ^id (R1 O3))"
    assert added in new.splitlines()
    # version 1 had no passes either (a deepening search makes one here)
    kept = [
        x
        for x in new.splitlines()
        if x != added and not x.startswith("  utility-guided search: ")
    ]
    assert kept[1:] == old.splitlines()[1:]


def test_a_plan_with_collisions_says_how_many_states_had_negative_utility(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    trace = traced(tmp_path, "rover/obstacles", "--set", "max-supporting-intentions=0")
    block = plan_block(explained(capsys, trace), 1)
    assert "    its trajectory has 10 states with negative utility" in block
    assert "    -200 from motive approaching" in block


def node_event(
    node: int, parent: int | None, role: str, status: str, **more: Any
) -> TaskNode:
    values: dict[str, Any] = {
        "goals": (AT_P1, AT_P2),
        "unsatisfied": (AT_P1, AT_P2),
        "intention": None,
        "goal": None,
        "conditions": (),
        "unmet": (),
        "reason": None,
    }
    values.update(more)
    return TaskNode(node=node, parent=parent, role=role, status=status, **values)


WHY = "means-ends analysis found no complete plan: forward-chaining search"


def forward_trace() -> Trace:
    """A run whose means-ends search failed and whose forward search did too."""
    events = (
        node_event(1, None, "top", "expanded"),
        node_event(1, None, "top", "forward", reason=WHY),
        node_event(2, 1, "forward", "candidate", intention="(go R1 P1)", goal=AT_P1),
        node_event(3, 1, "forward", "candidate", intention="(go R1 P2)", goal=AT_P2),
        node_event(
            3,
            1,
            "forward",
            "failed",
            intention="(go R1 P2)",
            reason="motion plan did not reach target",
        ),
        node_event(1, None, "top", "failed", reason="no candidate intention succeeded"),
    )
    started = RunStarted(
        command="plan",
        schema_version=SCHEMA_VERSION,
        pugu_version="0",
        trace_level="plan",
        inputs=(),
        settings={"parameters": {}, "max_motion_plans": 8},
    )
    return Trace(
        path="forward.jsonl",
        started=started,
        events=events,
        finished=RunFinished(status="no_plan", stats={"nodes": 3}),
        states=0,
        cut=False,
    )


def one_pass(top: int, budget: int, *steps: tuple[int, str, str]) -> list[TaskNode]:
    """A pass of utility-guided search with that budget: its top node's only
    candidate is cut by the budget, then forward chaining tries `steps`
    (node, intention, target) one motion plan deeper."""
    plans = f"at most {budget} motion plan{'' if budget == 1 else 's'}"
    go = {"intention": "(go R1 P1)", "goal": AT_P1}
    top_event = partial(node_event, top, None, "top", unsatisfied=(AT_P1,))
    return [
        top_event("pass", reason=f"pass {budget}: {plans}"),
        top_event("expanded"),
        top_event("candidate", **go),
        top_event("failed", **go, reason="motion-plan limit"),
        top_event("failed", reason="no candidate intention succeeded"),
        top_event("forward", reason=f"{WHY}, step {budget} of at most 8"),
        *(
            node_event(node, top, "forward", "candidate", intention=i, goal=g)
            for node, i, g in steps
        ),
    ]


def passes_trace() -> Trace:
    """Two passes of utility-guided search without a complete plan: the
    second pass (nodes 4 and 5) allows 2 motion plans."""
    events = (
        *one_pass(1, 1, (2, "(go R1 P1)", AT_P1), (3, "(go R1 P2)", AT_P2)),
        *one_pass(4, 2, (5, "(go R1 P2)", AT_P2)),
    )
    return replace(forward_trace(), path="passes.jsonl", events=events)


def test_utility_guided_passes_are_named_and_the_last_is_explained() -> None:
    trace = passes_trace()
    explanation = explain(trace)
    assert [p.reason for p in explanation.passes] == [
        "pass 1: at most 1 motion plan",
        "pass 2: at most 2 motion plans",
    ]
    assert [(p.node, p.budget) for p in explanation.passes] == [(1, 1), (4, 2)]
    top, step = explanation.nodes  # the last pass: its top node and its step
    assert (top.node, top.parent, step.node, step.parent) == (4, None, 5, 4)
    assert top.forward == (f"{WHY}, step 2 of at most 8",)
    (failure,) = explanation.failures
    assert (failure.kind, failure.node) == ("motion_limit", 4)
    assert failure.detail == "motion-plan limit: it would need more than 2 motion plans"
    text = [line for _, line in render_lines(explanation)]
    assert (
        "  utility-guided search: 2 passes, deepening the motion-plan budget from 1 "
        "to 2; the last pass is shown"
    ) in text
    nodes = [line for line in text if line.startswith("  node ")]
    assert [line.split(",")[0] for line in nodes] == [
        "  node 4 (top)",
        "  node 5 (forward of node 4)",
        "  node 4: (go R1 P1): motion-plan limit: it would need more than 2 motion "
        "plans",
        f"  node 4: the forward-chaining fallback ({WHY}",
    ]
    assert (
        f"  node 4: the forward-chaining fallback ({WHY}, step 2 of at most 8) found "
        "no complete plan either"
    ) in text
    assert explanation_json(explanation)["passes"] == [
        "pass 1: at most 1 motion plan",
        "pass 2: at most 2 motion plans",
    ]
    # without the pass events, every node shows, and the first top's failures
    unpassed = (
        e for e in trace.events if not (isinstance(e, TaskNode) and e.status == "pass")
    )
    paper = explain(replace(trace, events=tuple(unpassed)))
    assert paper.passes == () and [n.node for n in paper.nodes] == [1, 2, 3, 4, 5]
    assert paper.failures[0].node == 1
    assert paper.failures[0].detail.endswith("more than 8 motion plans")
    assert "utility-guided search" not in "".join(
        line for _, line in render_lines(paper)
    )
    assert explanation_json(paper)["passes"] == []


def test_forward_chaining_steps_are_nodes_of_their_own() -> None:
    top, first, second = task_nodes(forward_trace().events)
    assert top.forward == (WHY,)
    assert top.reasons == ("no candidate intention succeeded",)
    assert (first.role, first.parent, first.unretrieved) == ("forward", 1, ())
    assert [c.intention for c in first.candidates] == ["(go R1 P1)"]
    assert second.candidates[0].reasons == ("motion plan did not reach target",)


def test_explain_says_when_and_why_forward_chaining_was_used() -> None:
    text = [line for _, line in render_lines(explain(forward_trace()))]
    assert f"    fell back on forward-chaining search: {WHY}" in text
    assert (
        f"  node 2 (forward of node 1), a forward-chaining step: goals {AT_P1} {AT_P2}"
        in text
    )
    assert (
        "    exists because the forward-chaining search of node 1 tried an "
        "intention that applies in its state"
    ) in text
    assert f"    (go R1 P1) applies (target {AT_P1})" in text
    assert (
        f"    (go R1 P2) applies (target {AT_P2}); failed: motion plan did not "
        "reach target"
    ) in text
    steps = text[
        text.index(
            "  node 2 (forward of node 1), a forward-chaining step: "
            f"goals {AT_P1} {AT_P2}"
        ) :
    ]
    assert not any("no skill retrievable" in line for line in steps)
    assert "Why there is no plan" in text
    assert (
        f"  node 1: the forward-chaining fallback ({WHY}) found no complete plan either"
    ) in text


def test_forward_chaining_of_a_real_run_is_said_once_with_its_depth(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The pick-and-put Sussman anomaly: means-ends fails, forward chaining solves."""
    out = explained(capsys, traced(tmp_path, "blocks-hand/sussman"))
    started = [line for line in out.splitlines() if "fell back on" in line]
    assert started == [
        "    fell back on forward-chaining search: means-ends analysis found no "
        "complete plan: forward-chaining search, step 1 of at most 8"
    ]
    deeper = [line for line in out.splitlines() if "then went on" in line]
    assert deeper == [
        "    then went on, one motion plan deeper each time: forward-chaining "
        "search, step 6 of at most 8"
    ]
