"""The vacuum domain: a second domain, written only in the language.

It shares nothing with the rover: a world frame on a line instead of
egocentric polar coordinates, a battery, cells, a dock and an automatic door.
The same engines infer, simulate and plan with it, which is the point.
"""

from __future__ import annotations

import io
import re
import struct
from pathlib import Path

import pytest

import pugu
from pugu.cli import main
from pugu.domains import DOMAINS_DIR, resolve
from pugu.plans import PlanNode, PlanStatus, Role, TaskPlan
from pugu.plots.vacuum import draw_vacuum, plan_segments

VACUUM = DOMAINS_DIR / "vacuum"
ENGINES = [
    "match.py",
    "inference.py",
    "processing.py",
    "prediction.py",
    "utility.py",
    "cycle.py",
    "simulation.py",
    "motion.py",
    "task.py",
    "plans.py",
    *(f"fast/{p.name}" for p in (Path(pugu.__file__).parent / "fast").glob("*.py")),
]


def shape(plan: TaskPlan) -> list[tuple[str, ...]]:
    """Each motion plan's intentions, primary first."""
    return [tuple(i.text() for i in m.intentions) for m in plan.motion_plans]


def roles(node: PlanNode | None) -> list[Role]:
    """Every subproblem's role, depth first."""
    if node is None:
        return []
    return [node.role, *roles(node.down), *roles(node.right)]


@pytest.mark.parametrize(
    ("name", "path"),
    [
        ("vacuum/doorway", VACUUM / "scenarios" / "doorway.pug"),
        ("vacuum/recharge", VACUUM / "scenarios" / "recharge.pug"),
        ("vacuum/vacuum", VACUUM / "vacuum.pug"),
    ],
)
def test_shipped_names_resolve(name: str, path: Path) -> None:
    assert resolve(name) == path


def test_domain_is_clean_when_strict_and_canonical(
    capsys: pytest.CaptureFixture[str],
) -> None:
    files = sorted(str(p) for p in VACUUM.rglob("*.pug"))
    assert main(["check", "--strict", *files]) == 0
    assert main(["fmt", "--check", *files]) == 0
    assert capsys.readouterr().err == f"{len(files)} files in canonical form\n"


def test_engines_name_no_rover_vocabulary() -> None:
    pattern = re.compile(
        r"[\"'](robot|object|sensor|obstacle|move-rate|turn-rate)[\"']"
    )
    root = Path(pugu.__file__).parent
    for name in ENGINES:
        assert not pattern.search((root / name).read_text(encoding="utf-8")), name


def test_initial_beliefs_carry_numbers_and_judge_the_battery() -> None:
    state = pugu.infer(pugu.load_scenario("vacuum/recharge"))
    need = state.beliefs.get(("can-finish", ("V1", "C2")))
    assert need is not None and need.attr("need") == pytest.approx(0.5)
    assert state.beliefs.get(("robot-at", ("V1", "D1"))) is not None
    assert state.beliefs.get(("clean", ("C1",))) is None  # veracity 0 is not kept


def test_clean_belief_carries_its_surface_as_a_symbol() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    best = pugu.plan(problem).plans[0]
    clean = best.root.final.beliefs.get(("clean", ("C2",)))
    assert clean is not None and clean.attr("surface") == "carpet"


def test_closed_door_stops_the_robot_and_costs_utility() -> None:
    run = pugu.simulate(pugu.load_scenario("vacuum/doorway"), "(go-to V1 C1)")
    assert not run.satisfied
    assert {e.key for e in run.simulation.negative} == {("blocked", ("V1", "G1"))}
    robot = run.simulation.final.percepts.get("robot", "V1")
    assert robot is not None and robot.attr("x") == pytest.approx(1.45)


def test_doorway_needs_a_supporting_intention_in_a_down_subproblem() -> None:
    result = pugu.plan(pugu.load_scenario("vacuum/doorway"))
    assert result.status is PlanStatus.SOLVED
    (plan,) = result.plans
    assert shape(plan) == [("(go-to V1 C1)", "(open-door V1 G1)"), ("(vacuum V1 C1)",)]
    assert plan.root.down is not None and plan.root.right is None
    assert all(m.negative == () for m in plan.motion_plans)
    assert plan.utility == 10.0


def test_recharge_is_interleaved_in_a_right_subproblem() -> None:
    result = pugu.plan(pugu.load_scenario("vacuum/recharge"))
    assert result.status is PlanStatus.SOLVED
    best, other = result.plans
    assert [m[0] for m in shape(best)] == [
        "(go-to V1 C1)",
        "(vacuum V1 C1)",
        "(return-to V1 D1)",
        "(charge-for V1 C2 D1)",
        "(go-to V1 C2)",
        "(vacuum V1 C2)",
    ]
    assert Role.RIGHT in roles(best.root) and Role.DOWN in roles(best.root)
    assert best.utility == 20.0 and best.steps == 82
    # Cleaning the carpet first leaves the battery low on the way back.
    assert shape(other)[0] == ("(go-to V1 C2)",)
    assert other.utility < best.utility
    assert other.average_utility < best.average_utility


def test_a_full_battery_reaches_the_far_cell_at_once() -> None:
    problem = pugu.load_scenario("vacuum/recharge")
    percepts = [
        p.replaced({"battery": 1.0}) if p.kind == "robot" else p
        for p in pugu.infer(problem).percepts.items
    ]
    start = pugu.infer(problem, percepts)
    assert start.beliefs.veracity(("can-finish", ("V1", "C2"))) == 1.0
    run = pugu.simulate(problem, "(go-to V1 C2)", start=start)
    assert run.satisfied and run.utility == 0.0


def png_size(data: bytes) -> tuple[int, int]:
    """The width and height of a PNG, checking its signature and header chunk."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    length, kind = struct.unpack(">I4s", data[8:16])
    assert (length, kind) == (13, b"IHDR")
    width, height = struct.unpack(">II", data[16:24])
    assert data[-8:-4] == b"IEND"
    return width, height


@pytest.mark.parametrize("name", ["doorway", "recharge"])
def test_picture_of_the_best_plan_is_a_png(name: str) -> None:
    problem = pugu.load_scenario(f"vacuum/{name}", max_solutions=1)
    best = pugu.plan(problem).plans[0]
    segments = plan_segments(problem, best)
    assert [len(run) for _, run in segments] == [m.steps for m in best.motion_plans]
    figure = draw_vacuum(segments, f"vacuum/{name}", 0.15)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=60)
    width, height = png_size(buffer.getvalue())
    assert width > 300 and height > 300
