"""Pictures: the world-frame reconstruction, the figures and the animation."""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from helpers import intention, primary_target, rover  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.quiver import Quiver  # noqa: E402
from PIL import Image  # noqa: E402

from pugu.errors import PugError  # noqa: E402
from pugu.kb.load import Problem  # noqa: E402
from pugu.plots.animate import MAX_FRAMES, animate_run, frame_indices  # noqa: E402
from pugu.plots.figure import (  # noqa: E402
    OBSTACLE_COLOUR,
    draw_trajectory,
)
from pugu.plots.save import save_figure  # noqa: E402
from pugu.plots.series import draw_series  # noqa: E402
from pugu.plots.world import (  # noqa: E402
    Motion,
    Run,
    World,
    motions_of,
    place_run,
    series_beliefs,
    world_of,
)
from pugu.processing import initial_percepts  # noqa: E402
from pugu.simulation import trajectory  # noqa: E402
from pugu.task import plan_task  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"


def rover_free(name: str) -> Problem:
    """A shipped scenario of any domain, loaded."""
    from pugu.domains import resolve
    from pugu.kb.load import load_problem

    return load_problem(resolve(name))


def planned(name: str) -> tuple[Problem, World, Run]:
    problem = rover(name)
    motions = motions_of(problem, plan_task(problem).plans[0])
    world = world_of(motions[0].steps[0].state.percepts)
    return problem, world, place_run(world, "plan 1", motions)


def alone(problem: Problem, world: World, text: str) -> Run:
    primary = intention(text)
    target = primary_target(problem, primary)
    steps = tuple(trajectory(problem, initial_percepts(problem), [primary], target))
    return place_run(world, text, [Motion(text, target, steps)])


@pytest.fixture(scope="module")
def obstacles() -> tuple[Problem, World, Run]:
    return planned("obstacles")


@pytest.mark.parametrize("name", ["navigation", "selection"])
def test_objects_stay_put_in_the_world_frame(name: str) -> None:
    _, world, run = planned(name)
    where = {d.ident: (d.x, d.y) for d in world.statics}
    steps = [step for segment in run.segments for step in segment.steps]
    assert len(steps) == len(run.frames) == run.states
    for frame, step in zip(run.frames, steps, strict=True):
        for percept in step.state.percepts.of_kind("object"):
            distance, angle = percept.attr("distance"), percept.attr("angle")
            assert isinstance(distance, float) and isinstance(angle, float)
            x, y = frame.pose.place(distance, angle)
            assert (
                math.hypot(x - where[percept.ident][0], y - where[percept.ident][1])
                < 1e-9
            )


def test_obstacle_layout_matches_the_scenario_comment(
    obstacles: tuple[Problem, World, Run],
) -> None:
    _, world, _ = obstacles
    where = {d.ident: (round(d.x, 4), round(d.y, 4), d.role) for d in world.statics}
    assert where == {
        "O1": (2.0, -0.25, "obstacle"),
        "O2": (4.5, 0.45, "obstacle"),
        "O3": (7.5, 0.0, "target"),
    }


def test_turning_in_place_rotates_without_moving() -> None:
    problem, _, run = planned("navigation")
    turn = run.segments[0]
    assert turn.label == "(turn-to-oblique R1 O1)"
    assert all(f.pose.x == 0.0 and f.pose.y == 0.0 for f in turn.frames)
    last = turn.steps[-1].state.percepts.get("object", "O1")
    assert last is not None
    # Turning left by h moves the bearing of O1 from 60 degrees to 60 - h.
    assert turn.frames[-1].pose.heading == pytest.approx(
        60.0 - float(last.attr("angle") or 0)
    )
    assert run.segments[1].start == turn.frames[-1].pose  # the next plan continues
    del problem


def test_collisions_are_marked_only_without_avoidance(
    obstacles: tuple[Problem, World, Run],
) -> None:
    problem, world, run = obstacles
    assert run.collisions == ()
    straight = alone(problem, world, "move-to R1 O3")
    assert straight.collisions == ("O1", "O2")
    assert straight.utility < 0 < run.utility


def test_a_released_sensor_stays_where_it_was_dropped() -> None:
    _, _, run = planned("delivery")
    deposit = run.segments[-1]
    assert deposit.label == "(deposit R1 S1 O1)"
    carried = run.segments[1].frames[-1]
    (sensor,) = carried.movers
    assert (sensor.x, sensor.y) == pytest.approx((carried.pose.x, carried.pose.y))
    final = run.frames[-1].movers[0]
    assert (final.x, final.y) == pytest.approx((sensor.x, sensor.y))


def test_a_scene_without_egocentric_percepts_is_an_error() -> None:
    from pugu.domains import resolve
    from pugu.kb.load import load_problem

    problem = load_problem(resolve("vacuum/doorway"))
    with pytest.raises(PugError, match="nothing to draw in a world frame"):
        world_of(initial_percepts(problem))
    assert world_of(initial_percepts(problem), scene=False).statics == ()


def test_obstacle_centres_are_painted_in_the_obstacle_colour(
    tmp_path: Path, obstacles: tuple[Problem, World, Run]
) -> None:
    problem, world, run = obstacles
    figure = draw_trajectory(world, [run, alone(problem, world, "move-to R1 O3")], "t")
    path = tmp_path / "figure.png"
    save_figure(figure, path, dpi=int(figure.dpi))
    assert path.read_bytes()[:8] == PNG
    ax = figure.axes[0]
    red = tuple(int(OBSTACLE_COLOUR[i : i + 2], 16) for i in (1, 3, 5))
    with Image.open(path) as image:
        rgb = image.convert("RGB")
        height = rgb.height
        for disc in world.statics:
            px, py = ax.transData.transform((disc.x, disc.y))
            colour = rgb.getpixel((round(px), round(height - py)))
            assert (colour == red) is (disc.role == "obstacle"), disc.ident
        corner = ax.transAxes.transform((0.01, 0.99))
        assert rgb.getpixel((round(corner[0]), round(height - corner[1]))) == (
            255,
            255,
            255,
        )
    assert [p.name for p in tmp_path.iterdir()] == ["figure.png"]  # no temporaries


def test_series_has_rows_for_changing_attributes_then_controls(
    tmp_path: Path, obstacles: tuple[Problem, World, Run]
) -> None:
    problem, _, run = obstacles
    motions = [Motion(s.label, _target(problem), s.steps) for s in run.segments]
    beliefs = series_beliefs(problem, motions)
    assert beliefs[0] == ("robot-at", ("R1", "O3"))
    figure = draw_series(run, beliefs, "series")
    labels = [ax.get_ylabel() for ax in figure.axes]
    # Every numeric attribute that changes, grouped by entity (the robot's
    # radius and the objects' radii and types do not), then each control.
    assert labels == [
        "veracity",
        *(f"{o} ^{a}" for o in ("O1", "O2", "O3") for a in ("angle", "distance")),
        "move-rate\n(units/cycle)",
        "turn-rate\n(deg/cycle)",
        "utility",
    ]
    path = tmp_path / "series.svg"
    save_figure(figure, path)
    assert path.read_text(encoding="utf-8").lstrip().startswith("<?xml")


def _target(problem: Problem):  # type: ignore[no-untyped-def]
    return primary_target(problem, intention("move-to R1 O3"))


def test_animation_is_a_gif_with_the_frames_it_reports(
    tmp_path: Path, obstacles: tuple[Problem, World, Run]
) -> None:
    _, world, run = obstacles
    path = tmp_path / "run.gif"
    frames = animate_run(world, run, path, "obstacles", max_frames=5)
    assert path.read_bytes()[:6] == b"GIF89a"
    with Image.open(path) as image:
        assert getattr(image, "n_frames", 1) == frames == 5
        image.seek(frames - 1)
        image.convert("RGB")


@pytest.mark.parametrize(
    "count", [1, 2, MAX_FRAMES - 1, MAX_FRAMES, MAX_FRAMES + 1, 153]
)
def test_frame_indices_keep_the_ends_within_the_limit(count: int) -> None:
    indices = frame_indices(count)
    assert indices[0] == 0 and indices[-1] == count - 1
    assert indices == sorted(set(indices))
    assert len(indices) == min(count, MAX_FRAMES)


def test_saving_refuses_unknown_formats_and_missing_folders(tmp_path: Path) -> None:
    _, world, run = planned("navigation")
    figure = draw_trajectory(world, [run], "t")
    with pytest.raises(PugError, match="expected a file name ending in .png"):
        save_figure(figure, tmp_path / "x.jpg")
    with pytest.raises(PugError, match="no such folder"):
        save_figure(figure, tmp_path / "missing" / "x.png")
    with pytest.raises(PugError, match="ending in .gif"):
        animate_run(world, run, tmp_path / "x.png", "t")


# What the pictures draw and say (issue 24)


def _ranked_runs(name: str) -> tuple[World, list[Run]]:
    """Every ranked plan of a scenario, placed, as ``demo``'s comparison."""
    problem = rover(name)
    plans = plan_task(problem).plans
    first = motions_of(problem, plans[0])
    world = world_of(first[0].steps[0].state.percepts)
    runs = [
        place_run(world, f"plan {rank}", motions_of(problem, plan))
        for rank, plan in enumerate(plans, 1)
    ]
    return world, runs


def test_legend_symbols_are_the_shapes_drawn() -> None:
    world, runs = _ranked_runs("selection")
    figure = draw_trajectory(world, runs[:1], "t")
    ax = figure.axes[0]
    legend = ax.get_legend()
    assert legend is not None
    texts = [t.get_text() for t in legend.get_texts()]
    shown = dict(zip(texts, legend.legend_handles, strict=True))
    # the robot's discs and the sensors are circles in the picture and legend
    for label in ("robot at start (origin, facing +x)", "robot at end"):
        robot = shown[label]
        assert isinstance(robot, Circle) and not robot.get_fill()
    sensor = shown["sensor at end"]
    assert isinstance(sensor, Circle) and sensor.get_fill()
    sensors = [
        p
        for p in ax.patches
        if isinstance(p, Circle) and p.get_fill() and p.zorder == 6
    ]
    assert len(sensors) == 2
    assert all(p.get_facecolor() == sensor.get_facecolor() for p in sensors)
    markers = {line.get_marker() for line in ax.get_lines()}
    assert "D" not in markers  # no diamond the legend does not show


def test_labels_do_not_overlap_in_the_selection_comparison() -> None:
    world, runs = _ranked_runs("selection")
    assert len(runs) == 2
    figure = draw_trajectory(world, runs, "rover/selection: the ranked plans")
    figure.draw_without_rendering()
    renderer = figure.canvas.get_renderer()  # type: ignore[attr-defined]
    ax = figure.axes[0]
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in ax.texts]
    sensors = [(text, box) for text, box in boxes if text.startswith("S")]
    assert len(sensors) == 4  # S1 and S2 at the end of each plan
    for text, box in sensors:
        for other, other_box in boxes:
            if other_box is not box:
                assert not box.overlaps(other_box), (text, other)
        for patch in ax.patches:
            if isinstance(patch, Circle) and not patch.get_fill():  # a robot disc
                centre = ax.transData.transform(patch.center)
                edge = ax.transData.transform(
                    (patch.center[0] + patch.radius, patch.center[1])
                )
                radius = edge[0] - centre[0]
                corners = [(x, y) for x in (box.x0, box.x1) for y in (box.y0, box.y1)]
                distances = [math.dist(c, centre) for c in corners]
                assert min(distances) > radius or max(distances) < radius, text


def test_heading_marks_stop_at_the_end_pose(
    obstacles: tuple[Problem, World, Run],
) -> None:
    _, world, run = obstacles
    figure = draw_trajectory(world, [run], "t")
    end = run.frames[-1].pose
    arrows = 0
    for quiver in figure.axes[0].collections:
        if not isinstance(quiver, Quiver):
            continue
        bases = np.asarray(quiver.XY, dtype=float)
        lengths = np.hypot(
            np.asarray(quiver.U, dtype=float), np.asarray(quiver.V, dtype=float)
        )
        for (x, y), length in zip(bases.tolist(), lengths.tolist(), strict=True):
            arrows += 1
            assert length <= math.hypot(end.x - x, end.y - y) + 1e-9
    assert arrows > 20


def test_the_run_picture_has_axis_labels_and_a_legend(tmp_path: Path) -> None:
    from pugu.cli import main

    path = tmp_path / "run.png"
    assert main(["run", "rover/obstacles", "-o", str(path)]) == 0
    assert path.read_bytes()[:8] == PNG
    from pugu.execution.execute import Options
    from pugu.execution.picture import _legend, _scene
    from pugu.execution.worlds import run_in_world

    problem = rover("obstacles")
    result = run_in_world(problem, "builtin", options=Options())
    _, ax = _scene(problem, result)
    ax.plot([0, 1], [0, 0], label="executed")
    _legend(ax, problem, result, robot=True)
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x (world units)", "y (world units)")
    legend = ax.get_legend()
    assert legend is not None
    texts = [t.get_text() for t in legend.get_texts()]
    assert texts == ["obstacle", "target site", "planned", "executed", "robot at end"]


def test_the_vacuum_caption_is_wrapped_inside_the_figure() -> None:
    from pugu.plots.vacuum import CAPTION_WIDTH, draw_vacuum, plan_segments

    problem = rover_free("vacuum/recharge")
    best = plan_task(problem).plans[0]
    figure = draw_vacuum(plan_segments(problem, best), "recharge: best plan")
    figure.draw_without_rendering()
    caption = figure._supxlabel  # type: ignore[attr-defined]
    lines = caption.get_text().splitlines()
    assert len(lines) >= 2 and all(len(line) <= CAPTION_WIDTH for line in lines)
    box = caption.get_window_extent(figure.canvas.get_renderer())  # type: ignore[attr-defined]
    assert box.x0 >= 0 and box.x1 <= figure.bbox.x1
