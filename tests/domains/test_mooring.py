"""The mooring domain: PID control against a steady current (issue 20).

The shipped scenario ``mooring/hold-pid`` solves with the PID skill; with
proportional control alone its utility is measurably worse (the figures of
pugu/domains/mooring/README.md), and every command of that README runs as
documented.
"""

from __future__ import annotations

import json
import re
import shlex
import struct
from pathlib import Path

import pytest
from helpers import THRUST, boat_x, holding, mooring

from pugu.cli import main
from pugu.domains import DOMAINS_DIR
from pugu.plans import PlanStatus
from pugu.simulation import Ending, summarize
from pugu.task import plan_task

README = DOMAINS_DIR / "mooring" / "README.md"
FENCE = re.compile(r"```[^\n]*\n(.*?)```", re.S)
EXIT = re.compile(r"#.*?\bexit\s+(\d+)")
BUOY = 3.1


def readme_commands() -> list[str]:
    text = README.read_text(encoding="utf-8")
    return [
        line.strip()
        for block in FENCE.findall(text)
        for line in block.splitlines()
        if line.strip().startswith("pugu ")
    ]


def test_the_scenario_solves_with_the_pid_skill() -> None:
    result = plan_task(mooring())
    assert result.status is PlanStatus.SOLVED
    (plan, *_) = result.plans
    (motion,) = plan.motion_plans
    assert [i.text() for i in motion.intentions] == ["(hold-pid B1 M1)"]
    assert motion.steps == 15
    assert motion.utility == pytest.approx(8.6)
    assert plan.average_utility == pytest.approx(8.6 / 15)


def _summary(skill: str, **settings: float):  # type: ignore[no-untyped-def]
    problem = mooring(**settings)
    steps = holding(problem, skill)
    first = steps[0]
    rule = problem.kb.skill(skill)
    assert rule is not None
    from pugu.mind.intentions import Intention, target_of

    intention = Intention(skill, ("B1", "M1"))
    return steps, summarize(
        problem,
        steps,
        first.state.percepts,
        [intention],
        target_of(rule, intention.args),
    )


def test_proportional_control_alone_stops_short_and_is_worse() -> None:
    pid_steps, pid = _summary("hold-pid")
    p_steps, p = _summary("hold")
    assert pid.ending is Ending.SATISFIED and pid.steps == 15
    assert p.ending is Ending.STILL and p.steps == 49
    assert p.utility == pytest.approx(-4.9) and pid.utility == pytest.approx(8.6)
    assert pid.average_utility - p.average_utility > 0.6
    # it settles where its thrust matches the current, 10 cm short
    assert BUOY - boat_x(p_steps[-1].state.percepts) == pytest.approx(0.1)
    assert dict(p_steps[-2].controls)[THRUST] == pytest.approx(0.05)
    assert abs(BUOY - boat_x(pid_steps[-1].state.percepts)) <= 0.02


def test_a_high_proportional_gain_oscillates() -> None:
    steps, summary = _summary("hold", hold_gain=5.0)
    assert summary.ending is Ending.STEP_LIMIT and summary.steps == 500
    xs = [boat_x(step.state.percepts) - BUOY for step in steps]
    crossings = sum(1 for a, b in zip(xs, xs[1:], strict=False) if a * b < 0)
    assert crossings > 400
    assert summary.utility == pytest.approx(-50.0)


def test_each_gain_matters() -> None:
    _, pi = _summary("hold-pid", derivative_gain=0.0)
    _, pd = _summary("hold-pid", integral_gain=0.0)
    assert pi.ending is Ending.SATISFIED and pi.steps == 16
    assert pd.ending is Ending.STILL and pd.steps == 70


def test_the_readme_has_its_commands() -> None:
    assert len(readme_commands()) == 6


@pytest.mark.parametrize(
    "line", readme_commands(), ids=lambda line: line.split(" #")[0]
)
def test_readme_command_exits_as_documented(
    line: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(tmp_path)
    found = EXIT.search(line)
    code = main(shlex.split(line, comments=True)[1:])
    out, err = capsys.readouterr()
    assert code == (int(found.group(1)) if found else 0), out + err
    assert "Traceback" not in out + err
    if " plot " in line:
        picture = (tmp_path / "mooring-pid.png").read_bytes()
        assert picture[:8] == b"\x89PNG\r\n\x1a\n"
        width, height = struct.unpack(">II", picture[16:24])
        assert width > 600 and height > 400
        assert "15 states, utility 8.6" in out and "49 states, utility -4.9" in out


def test_the_shipped_picture_is_the_documented_command_s() -> None:
    assert (DOMAINS_DIR.parents[1] / "docs" / "images" / "mooring-pid.png").is_file()
    assert "-o docs/images/mooring-pid.png" in README.read_text(
        encoding="utf-8"
    ).replace("\n", " ").replace("M1)' -o", "M1)' -o")


def test_a_pid_plan_is_deterministic_and_traced_in_schema(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    strip = re.compile(r'"seconds": [0-9.e-]+')
    outputs = []
    for number in (1, 2):
        trace = tmp_path / f"run{number}.jsonl"  # validated by tests/conftest.py
        assert main(["plan", "mooring/hold-pid", "--json", "--trace", str(trace)]) == 0
        outputs.append(strip.sub("", capsys.readouterr().out))
    assert outputs[0] == outputs[1]  # but for the wall-clock seconds
    first, second = ((tmp_path / f"run{n}.jsonl").read_text() for n in (1, 2))
    assert strip.sub("", first) == strip.sub("", second)
    assert '"intention": "(hold-pid B1 M1)"' in first
    assert main(["explain", str(tmp_path / "run1.jsonl")]) == 0
    assert "hold-pid" in capsys.readouterr().out


def test_the_boat_is_executed_in_the_world_made_from_its_knowledge(
    capsys: pytest.CaptureFixture[str],
) -> None:
    """`--world auto` picks the knowledge world (the boat is no rover); the
    off-station cost is no constraint (`:violation nil`), so the run is clean."""
    capsys.readouterr()
    assert main(["run", "mooring/hold-pid", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["world"] == "knowledge" and report["success"] is True
    assert (report["violations"], report["clean"], report["cycles"]) == (0, True, 14)
