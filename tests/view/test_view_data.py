"""The viewer's page data, page and server (issue 25, item 1), without a browser."""

from __future__ import annotations

import json
import math
import re
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from pugu.cli import main
from pugu.plots.world import Pose
from pugu.view.data import page_data
from pugu.view.geometry import fit_pose
from pugu.view.index import TraceIndex, index_trace
from pugu.view.page import page_html
from pugu.view.serve import serve


def lines(path: Path) -> list[dict[str, Any]]:
    return [json.loads(x) for x in path.read_text(encoding="utf-8").splitlines()]


def made(folder: Path, *args: str) -> Path:
    """A trace written by ``pugu ARGS --trace FILE``."""
    path = folder / f"{args[0]}-{args[1].replace('/', '-')}.jsonl"
    assert main([*args, "--trace", str(path)]) in (0, 1)
    return path


@pytest.fixture(scope="module")
def obstacles(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("trace")
    return made(folder, "plan", "rover/obstacles", "--trace-level", "all")


@pytest.fixture(scope="module")
def data(obstacles: Path) -> dict[str, Any]:
    from pugu.cli.view import _data

    index = index_trace(obstacles)
    from pugu.cli.view import _traced_problem

    problem, _, note = _traced_problem(obstacles, index)
    assert problem is not None, note
    return _data(index, problem, "obstacles", note, embed=True)


def test_every_node_of_the_plan_tree_is_in_the_data(
    obstacles: Path, data: dict[str, Any]
) -> None:
    events = lines(obstacles)
    traced = {e["node"] for e in events if e["event"] == "task_node"}
    shown = {n["node"] for n in data["explanation"]["nodes"]}
    assert shown == traced and shown
    candidates = {
        (e["node"], e["intention"])
        for e in events
        if e["event"] == "task_node" and e["status"] == "candidate"
    }
    assert candidates == {
        (n["node"], c["intention"])
        for n in data["explanation"]["nodes"]
        for c in n["candidates"]
    }


def test_the_page_says_what_pugu_explain_says(
    obstacles: Path, data: dict[str, Any], capsys: pytest.CaptureFixture[str]
) -> None:
    capsys.readouterr()
    assert main(["explain", str(obstacles)]) == 0
    said = capsys.readouterr().out
    assert "\n".join(data["explanation_text"]).strip() == said.strip()
    assert "was added to repair the negative utility" in said


def test_states_are_the_traces_own(obstacles: Path, data: dict[str, Any]) -> None:
    states = [e for e in lines(obstacles) if e["event"] == "state"]
    shown = data["states"]
    assert sum(len(v) for v in shown.values()) == len(states) == 282
    for state in states:
        assert shown[state["simulation"]][state["step"]] == state


def test_simulations_and_alternatives_are_the_traces(
    obstacles: Path, data: dict[str, Any]
) -> None:
    events = lines(obstacles)
    sims = [e for e in events if e["event"] == "simulation"]
    assert [s["simulation"] for s in data["simulations"]] == [
        s["simulation"] for s in sims
    ]
    assert [s["utility"] for s in data["simulations"]] == [s["utility"] for s in sims]
    chosen = [s for s in data["simulations"] if s["motion_plan"] is not None]
    assert [list(s["intentions"]) for s in chosen] == [
        ["(move-to R1 O3)", "(avoid-on-left R1 O1)", "(avoid-on-right R1 O2)"]
    ]
    candidates = [e for e in events if e["event"] == "motion_candidate"]
    assert len(data["candidates"]) == len(candidates) == 4
    alternatives = [
        a
        for s in data["explanation"]["searches"]
        for r in s["repairs"]
        for a in r["alternatives"]
    ]
    assert sorted(a["utility"] for a in alternatives) == sorted(
        c["utility"] for c in candidates
    )


def test_the_chosen_simulations_path_is_the_plots(data: dict[str, Any]) -> None:
    """Placed from the trace's controls, it is the best plan replayed (pugu plot)."""
    chosen = next(s for s in data["simulations"] if s["motion_plan"] == 0)
    best = data["best_run"][0]["poses"]
    assert len(chosen["path"]) == len(best) == 86
    for mine, theirs in zip(chosen["path"], best, strict=True):
        assert mine == pytest.approx(theirs, abs=1e-6)
    ends = best[-1]
    target = next(s for s in data["world"]["statics"] if s["id"] == "O3")
    assert math.dist(ends[:2], (target["x"], target["y"])) < 0.8


def test_the_page_is_one_file_with_its_data(data: dict[str, Any]) -> None:
    page = page_html(data)
    found = re.search(
        r'<script type="application/json" id="pugu-data">(.*?)</script>', page, re.S
    )
    assert found is not None
    assert json.loads(found[1]) == json.loads(json.dumps(data))
    assert "<link" not in page and " src=" not in page  # nothing fetched
    urls = set(re.findall(r"https?://[^\s\"'`]+", page))
    assert urls == {"http://www.w3.org/2000/svg"}  # a namespace, never fetched
    assert "default-src 'none'" in page


def test_knowledge_text_cannot_close_the_data_element(
    data: dict[str, Any],
) -> None:
    tricky = dict(data, title="</script><script>alert(1)</script>")
    page = page_html(tricky)
    assert page.count("</script>") == 2  # the data's and the script's


def test_a_trace_whose_scenario_is_gone_still_shows(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from helpers import straight_scenario

    scenario = straight_scenario(tmp_path)
    trace = tmp_path / "straight.jsonl"
    assert main(["plan", str(scenario), "--trace", str(trace)]) == 0
    scenario.unlink()
    page = tmp_path / "straight.html"
    assert main(["view", str(trace), "--export", str(page)]) == 0
    text = page.read_text(encoding="utf-8")
    assert '"world":null' in text and "no world picture:" in text
    assert "straight.pug" in text and '"best_run":null' in text


def test_a_plan_level_trace_says_what_it_left_out(tmp_path: Path) -> None:
    trace = made(tmp_path, "plan", "rover/obstacles", "--trace-level", "plan")
    index = index_trace(trace)
    shown = page_data(index, title="t")
    assert shown["level"]["name"] == "plan"
    assert "no simulated states" in shown["level"]["left_out"]
    assert shown["simulations"] == [] and shown["states"] == {}
    assert {n["node"] for n in shown["explanation"]["nodes"]} == {1}


def test_an_execution_shows_cycles_divergences_and_replans(tmp_path: Path) -> None:
    trace = made(
        tmp_path, "run", "rover/obstacles", "--surprise", "add:O9:4.5,-0.3,0.4@20"
    )
    events = lines(trace)
    from pugu.cli.view import _data, _traced_problem

    index = index_trace(trace)
    problem, _, _ = _traced_problem(trace, index)
    shown = _data(index, problem, "run", "", embed=True)["execution"]
    executed = [e for e in events if e["event"] == "executed"]
    assert len(shown["cycles"]) == len(executed) > 20
    assert [d["cycle"] for d in shown["divergences"]] == [
        e["cycle"] for e in events if e["event"] == "divergence"
    ]
    assert [r["cycle"] for r in shown["replans"]] == [20]
    assert shown["cycles"][0]["pose"] == pytest.approx([0, 0, 0], abs=1e-6)
    appeared = {s["id"]: s for s in shown["appeared"]}
    assert set(appeared) == {"O9"} and appeared["O9"]["cycle"] == 20
    assert (appeared["O9"]["x"], appeared["O9"]["y"]) == pytest.approx(
        (4.5, -0.3), abs=0.05
    )


def test_a_pose_is_recovered_from_what_is_seen() -> None:
    pose = Pose(1.5, -2.0, 33.0)
    anchors = {"A": (4.0, 1.0), "B": (-1.0, 3.0), "C": (2.0, -4.0)}
    seen = {}
    for name, (x, y) in anchors.items():
        dx, dy = x - pose.x, y - pose.y
        turn = math.radians(-pose.heading)
        seen[name] = (
            dx * math.cos(turn) - dy * math.sin(turn),
            dx * math.sin(turn) + dy * math.cos(turn),
        )
    found = fit_pose(anchors, seen)
    assert found is not None
    assert (found.x, found.y, found.heading) == pytest.approx((1.5, -2.0, 33.0))
    assert fit_pose({"A": (0.0, 0.0)}, {"A": (1.0, 0.0)}) is None


def test_the_index_reads_one_state_at_a_time(obstacles: Path) -> None:
    index = index_trace(obstacles)
    states = [e for e in lines(obstacles) if e["event"] == "state"]
    assert index.trace.states == len(states)
    assert index.state(4, 85) == states[-1]
    assert index.state(4, 86) is None and index.state(9, 0) is None


# The command


def test_view_exports_a_trace_and_a_scenario(
    tmp_path: Path, obstacles: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    page = tmp_path / "page.html"
    assert main(["view", str(obstacles), "--export", str(page)]) == 0
    out, err = capsys.readouterr()
    assert (out, err) == ("", f"wrote {page} (page)\n")
    assert '"best_run":[{' in page.read_text(encoding="utf-8")
    planned = tmp_path / "planned.html"
    args = ["view", "rover/navigation", "--export", str(planned)]
    assert main([*args, "--set", "look-ahead=2"]) == 0
    text = planned.read_text(encoding="utf-8")
    assert '"look-ahead":2.0' in text and '"name":"all"' in text


@pytest.mark.parametrize("flag", ["-o", "--output", "--export"])
def test_view_writes_its_page_with_o_output_or_export(
    flag: str, tmp_path: Path, obstacles: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # -o/--output names every command's main output; --export stays (issue 24).
    page = tmp_path / "page.html"
    page.write_text("an earlier page", encoding="utf-8")
    assert main(["view", str(obstacles), flag, str(page)]) == 0
    assert capsys.readouterr().err == (
        f"wrote {page} (page; replaced an earlier page.html)\n"
    )
    assert '"best_run":[{' in page.read_text(encoding="utf-8")


def test_view_refuses_bad_input(
    tmp_path: Path,
    tmp_path_factory: pytest.TempPathFactory,
    obstacles: Path,
    capsys: pytest.CaptureFixture[str],
) -> None:
    bad = tmp_path_factory.mktemp("broken") / "bad.jsonl"  # out of tmp_path's check
    bad.write_text('{"event": "nothing"}\n', encoding="utf-8")
    assert main(["view", str(bad), "--export", str(tmp_path / "x.html")]) == 2
    err = capsys.readouterr().err
    assert f"{bad}:1:" in err and "Traceback" not in err
    assert main(["view", str(obstacles), "--set", "look-ahead=2"]) == 2
    assert "leave out --set" in capsys.readouterr().err
    copy = tmp_path / "copy.jsonl"
    copy.write_bytes(obstacles.read_bytes())
    assert main(["view", str(copy), "--export", str(copy)]) == 2  # its input
    assert copy.read_bytes() == obstacles.read_bytes()
    assert not (tmp_path / "x.html").exists()


# The server


@pytest.fixture
def server(obstacles: Path) -> Iterator[tuple[str, TraceIndex]]:
    from pugu.cli.view import _data, _replanner, _traced_problem

    index = index_trace(obstacles)
    problem, base, _ = _traced_problem(obstacles, index)
    assert problem is not None
    shown = _data(index, problem, "served", "", embed=False)
    running = serve(shown, index, _replanner(problem, base))
    try:
        yield running.url, index
    finally:
        running.shutdown()
        running.server_close()


def fetch(url: str, body: object = None) -> tuple[int, Any]:
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(url, data=data, method="POST" if data else "GET")
    request.add_header("Content-Type", "application/json")  # as the page sends
    try:
        with urllib.request.urlopen(request, timeout=60) as reply:
            raw = reply.read()
            status = reply.status
    except urllib.error.HTTPError as error:
        raw, status = error.read(), error.code
    text = raw.decode("utf-8")
    return status, text if text.startswith("<!DOCTYPE") else json.loads(text)


def test_the_server_serves_the_page_states_and_replans(
    server: tuple[str, TraceIndex], obstacles: Path
) -> None:
    url, index = server
    status, page = fetch(url)
    assert status == 200 and '"served":true' in page and '"states":null' in page
    first = [e for e in lines(obstacles) if e["event"] == "state"][0]
    assert f'"first_state":{json.dumps(first, separators=(",", ":"))}' in page
    status, shown = fetch(url + "data.json")
    assert status == 200 and shown["first_state"] == first and shown["states"] is None
    assert fetch(url + "state?simulation=4&step=85") == (200, index.state(4, 85))
    assert fetch(url + "state?simulation=4&step=86")[0] == 404
    assert fetch(url + "state?simulation=x")[0] == 400
    status, again = fetch(url + "replan", {"sets": ["avoid-gain=0"]})
    assert status == 200 and again["replan"]["sets"] == ["avoid-gain=0"]
    assert again["trace"]["settings"]["parameters"]["avoid-gain"] == 0.0
    assert again["ranking"] and again["best_run"]
    status, error = fetch(url + "replan", {"sets": ["no-such-setting=1"]})
    assert status == 400 and "no-such-setting" in error["error"]
    assert fetch(url + "replan", {"nope": 1})[0] == 400
    assert fetch(url + "elsewhere")[0] == 404
