"""Pictures for any domain (issue 18, item 6).

``pugu plot --series`` draws every shipped scenario and a domain with no
entity of type ``robot``: the rows are the veracities, every numeric
attribute that changes (grouped by entity), the controls and the utility.
A domain that declares its positions, ``(positions (TYPE ^X ^Y) ...)``, is
drawn in the world frame. The images are decoded and their pixels read.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from PIL import Image, ImageChops  # noqa: E402

from pugu.cli import main  # noqa: E402
from pugu.domains import resolve, shipped_files  # noqa: E402
from pugu.kb.load import Problem, load_problem  # noqa: E402
from pugu.plots.changes import MAX_ROWS, state_rows  # noqa: E402
from pugu.plots.figure import OBSTACLE_COLOUR, PATH_COLOURS  # noqa: E402
from pugu.plots.positions import declared_positions, place_positions  # noqa: E402
from pugu.plots.positions_figure import draw_positions  # noqa: E402
from pugu.plots.save import save_figure  # noqa: E402
from pugu.plots.series import draw_series  # noqa: E402
from pugu.plots.world import (  # noqa: E402
    motions_of,
    place_run,
    series_beliefs,
    world_of,
)
from pugu.processing import initial_percepts  # noqa: E402
from pugu.task import plan_task  # noqa: E402

SCENARIOS = sorted(
    f"{p.parent.parent.name}/{p.stem}"
    for p in shipped_files()
    if p.parent.name == "scenarios"
)

TANK_KNOWLEDGE = """\
(concepts
  ((full ^id ?t)
   :elements ((tank ^id ?t ^level ?l))
   :veracity ?l))
(skills
  ((fill ?t)
   :elements ((tank ^id ?t))
   :control ((tank ^id ?t ^inflow (* 0.5 $MISMATCH)))
   :target (full ^id ?t)))
(motives
  ((full ^id ?t) :conditions ((full ^id ?t)) :function 10.0 :type achievement))
(processes
  ((pour ?t)
   :elements ((tank ^id ?t ^level ?l ^inflow ?q))
   :changes ((tank ^id ?t ^level (min ?q (- 1.0 ?l))))))
"""

TANK = """\
(scenario tank
  :knowledge ("tank.pug")
  :percepts ((tank ^id T1 ^level 0.2 ^capacity 3.0))
  :controls ((tank ^inflow (0.0 0.1)))
  :goals ((full ^id T1)))
"""


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return code, out, err


def decoded(path: Path) -> Image.Image:
    """The PNG at `path`, decoded in full (a truncated file fails here)."""
    with Image.open(path) as image:
        assert image.format == "PNG"
        image.load()
        return image.convert("RGB")


def colours(image: Image.Image) -> set[tuple[int, int, int]]:
    found = image.getcolors(maxcolors=1 << 20) or []
    return {(c[0], c[1], c[2]) for _, c in found if isinstance(c, tuple)}


def rgb(colour: str) -> tuple[int, int, int]:
    return (int(colour[1:3], 16), int(colour[3:5], 16), int(colour[5:7], 16))


def test_every_shipped_scenario_is_listed() -> None:
    assert {"drone/deliver", "drone/no-fly", "drone/recharge-first"} <= set(SCENARIOS)
    assert {"blocks/sussman", "gripper/two-balls", "vacuum/recharge"} <= set(SCENARIOS)


@pytest.mark.parametrize("name", SCENARIOS)
def test_series_draws_every_shipped_scenario(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "series.png"
    code, text, _ = run(capsys, "plot", name, "--series", "-o", str(out), "--json")
    assert code == 0
    body = json.loads(text)
    assert body["files"] == [{"path": str(out), "kind": "series"}]
    image = decoded(out)
    # The figure is 8 inches wide at 150 dpi, and at least four rows high.
    assert image.width == 1200 and image.height >= 150 * (1.2 + 1.25 * 4)
    assert PATH_COLOURS[0] in {f"#{r:02x}{g:02x}{b:02x}" for r, g, b in colours(image)}


def test_a_domain_with_no_robot_draws_its_series(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "tank.pug").write_text(TANK_KNOWLEDGE, encoding="utf-8")
    (tmp_path / "scenario.pug").write_text(TANK, encoding="utf-8")
    problem = load_problem(tmp_path / "scenario.pug")
    assert not initial_percepts(problem).of_kind("robot")
    out = tmp_path / "tank.png"
    code, _, err = run(
        capsys, "plot", str(tmp_path / "scenario.pug"), "--series", "-o", str(out)
    )
    assert code == 0 and f"wrote {out} (series)" in err
    image = decoded(out)
    assert image.width == 1200
    figure = series_figure(problem)
    # ^capacity never changes, ^inflow is a control: a row of its own.
    assert [ax.get_ylabel() for ax in figure.axes] == [
        "veracity",
        "T1 ^level",
        "inflow\n(per cycle)",
        "utility",
    ]
    level = figure.axes[1].get_lines()[0].get_ydata()
    assert level[0] == pytest.approx(0.2) and level[-1] >= 0.99
    assert all(b >= a for a, b in zip(level, level[1:], strict=False))


def test_without_positions_a_world_picture_says_what_would_make_one(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "tank.pug").write_text(TANK_KNOWLEDGE, encoding="utf-8")
    (tmp_path / "scenario.pug").write_text(TANK, encoding="utf-8")
    code, _, err = run(
        capsys, "plot", str(tmp_path / "scenario.pug"), "-o", str(tmp_path / "x.png")
    )
    assert code == 2
    assert "declares no (positions (TYPE ^X ^Y) ...)" in err
    assert "--series still draws the run" in err
    assert not (tmp_path / "x.png").exists()


def series_figure(problem: Problem):  # type: ignore[no-untyped-def]
    motions = motions_of(problem, plan_task(problem).plans[0])
    world = world_of(initial_percepts(problem), scene=False)
    run = place_run(world, "plan 1", motions)
    return draw_series(run, series_beliefs(problem, motions), "t")


def test_series_rows_are_grouped_by_entity_for_the_vacuum() -> None:
    figure = series_figure(load_problem(resolve("vacuum/recharge")))
    assert [ax.get_ylabel() for ax in figure.axes] == [
        "veracity",
        "C1 ^dirt",
        "C2 ^dirt",
        "V1 ^battery",
        "V1 ^x",
        "charge-rate\n(per cycle)",
        "speed\n(m/cycle)",
        "suction\n(per cycle)",
        "utility",
    ]
    # Every motion plan's start is a dotted line on every row.
    starts = [
        line for line in figure.axes[1].get_lines() if line.get_linestyle() == ":"
    ]
    assert len(starts) == 6


def test_a_large_scene_is_drawn_by_type_and_attribute() -> None:
    problem = load_problem(resolve("waypoints/four-sites"))
    motions = motions_of(problem, plan_task(problem).plans[0])
    steps = [s for m in motions for s in m.steps]
    controls = sorted({k for s in steps for k, v in s.controls if v != 0.0})
    rows = state_rows(steps, controls)
    assert not rows.by_entity and rows.left_out == 0
    assert [r.label for r in rows.rows] == [
        "object ^angle",
        "object ^distance",
        "sensor ^angle",
        "sensor ^distance",
        "sensor ^held",
    ]
    assert [line.label for line in rows.rows[0].lines] == ["O1", "O2", "O3", "O4"]
    assert len(rows.rows) <= MAX_ROWS


def test_the_drone_is_drawn_in_the_world_frame(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "no-fly.png"
    code, text, _ = run(capsys, "plot", "drone/no-fly", "-o", str(out), "--json")
    assert code == 0
    assert json.loads(text)["files"] == [{"path": str(out), "kind": "trajectory"}]
    image = decoded(out)
    problem = load_problem(resolve("drone/no-fly"))
    figure = world_figure(problem)
    ax = figure.axes[0]
    assert ax.get_xlabel() == "x (world frame)"
    save_figure(figure, tmp_path / "again.png")
    assert (tmp_path / "again.png").read_bytes() == out.read_bytes()  # deterministic
    height, scale = image.height, image.width / (figure.get_figwidth() * figure.dpi)

    def pixel(x: float, y: float) -> tuple[int, int, int]:
        px, py = ax.transData.transform((x, y)) * scale
        colour = image.getpixel((round(px), round(height - py)))
        assert isinstance(colour, tuple)
        return (colour[0], colour[1], colour[2])

    # The no-fly zone Z1, declared first of the types that stay put, is red:
    # a light fill inside (off the grid lines), its edge on its circle.
    fill = pixel(4.3, 0.55)
    red = rgb(OBSTACLE_COLOUR)
    blended = tuple(round(0.18 * c + 0.82 * 255) for c in red)
    assert all(abs(a - b) <= 2 for a, b in zip(fill, blended, strict=True))
    assert pixel(4.0, 0.3 + 1.2) == red
    # The drone's path passes south of the zone, drawn in the first path colour.
    placed = place_positions(
        declared_positions(problem),
        "plan 1",
        [(m.label, m.steps) for m in motions_of(problem, plan_task(problem).plans[0])],
        initial_percepts(problem),
    )
    (drone,) = placed.movers
    assert drone.ident == "D1" and min(drone.ys) < -0.9
    passing = min(drone.known, key=lambda i: abs(drone.xs[i] - 4.0))
    assert pixel(drone.xs[passing], drone.ys[passing]) == rgb(PATH_COLOURS[0])
    for step in drone.known:  # never inside the zone
        assert math.hypot(drone.xs[step] - 4.0, drone.ys[step] - 0.3) > 1.2 + 0.2


def world_figure(problem: Problem):  # type: ignore[no-untyped-def]
    motions = motions_of(problem, plan_task(problem).plans[0])
    declared = declared_positions(problem)
    placed = place_positions(
        declared,
        "plan 1",
        [(m.label, m.steps) for m in motions],
        initial_percepts(problem),
    )
    return draw_positions([placed], list(declared), f"{problem.name}: plan 1")


@pytest.mark.parametrize("name", ["drone/deliver", "drone/recharge-first"])
def test_every_drone_scenario_has_a_world_picture_and_a_comparison(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "world.png"
    code, _, _ = run(capsys, "plot", name, "-o", str(out))
    assert code == 0 and decoded(out).width > 600
    compare = "(fly-to D1 S1)"
    code, text, _ = run(
        capsys, "plot", name, "--compare", compare, "-o", str(out), "--json"
    )
    assert code == 0
    assert [r["label"] for r in json.loads(text)["runs"]] == ["plan 1", compare]
    decoded(out)


def test_a_positions_domain_is_not_animated(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(
        capsys, "plot", "drone/deliver", "--animate", str(tmp_path / "run.gif")
    )
    assert code == 2
    assert "placed by its (positions ...) declaration: leave out --animate" in err
    assert list(tmp_path.iterdir()) == []


def test_the_readme_picture_is_what_its_documented_command_draws(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    root = Path(__file__).resolve().parents[2]
    readme = (root / "README.md").read_text(encoding="utf-8")
    assert "(docs/images/drone-no-fly.png)" in readme
    assert "`pugu plot drone/no-fly -o docs/images/drone-no-fly.png`" in readme
    out = tmp_path / "drone-no-fly.png"
    assert run(capsys, "plot", "drone/no-fly", "-o", str(out))[0] == 0
    shipped = decoded(root / "docs" / "images" / "drone-no-fly.png")
    drawn = decoded(out)
    assert shipped.size == drawn.size
    # Loosely (another matplotlib may shade edges differently): the same
    # colours cover nearly the same pixels.
    same = ImageChops.difference(shipped, drawn).convert("L").histogram()[0]
    assert same >= 0.98 * shipped.width * shipped.height


def test_sampled_futures_of_a_positions_picture_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The fan is drawn only in the rover's egocentric picture: a drone's
    picture said it drew four futures it did not draw (found in review)."""
    out = tmp_path / "fan.png"
    code, _, err = run(capsys, "plot", "drone/no-fly", "--samples", "4", "-o", str(out))
    assert code == 2 and not out.exists()
    assert "(positions ...) declaration, which does not draw them yet" in err
