"""``pugu plot SCENARIO|TRACE -o out.png``: a run drawn in the world frame.

A SCENARIO is planned and its best plan drawn, or, with ``--plan
PLAN.json``, a saved plan is replayed. A TRACE (a path ending in
``.jsonl``, written by ``--trace``) is replayed from the problem file it
names, found by name and checked by content hash, with the settings it
recorded (`pugu.cli.replay`): a trace keeps beliefs and controls but not the
percepts, so reloading the scenario is what gives the positions and radii.

``--compare '(SKILL ENTITY ...) ...'`` (repeatable) overlays other
intention sets simulated from the initial state, as the paper's Figure 1
sets the planned motion plan against ``(move-to R1 O3)`` alone. ``--series``
draws veracities, controls and utility over time instead of the world
picture (with ``--compare``, every run on the same rows, one colour
each); ``--animate OUT.gif`` also writes an animation of the run. The
output format follows the extension (.png, .svg, .pdf). Each file written
is named on stderr (``wrote NAME.png (trajectory)``), with a word when it
replaced an earlier file of that name. Matplotlib is
imported only when a picture is drawn, so other commands start fast.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click

from pugu.cli.options import emit_json, json_option, load, set_option
from pugu.cli.replay import (
    check_replay,
    plan_options,
    primary_target,
    read_plan,
    read_trace,
    replay,
)
from pugu.cli.written import present, say_wrote
from pugu.errors import PugError, PugScenarioError
from pugu.files import refuse_inputs
from pugu.kb.load import Problem
from pugu.lang.reader import read_text
from pugu.lang.sexpr import SAtom, SList
from pugu.lang.syntax import PositionDef
from pugu.mind.intentions import Intention
from pugu.mind.state import Percepts
from pugu.notation import parse_intention
from pugu.plans import TaskPlan
from pugu.plots.positions import declared_positions, place_positions
from pugu.plots.world import (
    Motion,
    Run,
    World,
    intentions_label,
    motions_of,
    place_run,
    sampled_runs,
    world_of,
)
from pugu.processing import initial_percepts
from pugu.simulation import trajectory
from pugu.task import plan_task
from pugu.trace.render import count


class NothingToDraw(PugError):
    """The scenario has no plan to draw (exit 1, as for ``pugu plan``)."""

    exit_code = 1


@dataclass(frozen=True, slots=True)
class Drawing:
    """What a picture shows: the problem, the run's label and its motion plans."""

    problem: Problem
    label: str
    motions: tuple[Motion, ...]
    plan: TaskPlan | None = None  # the plan drawn, when a SCENARIO was planned

    @property
    def first(self) -> Percepts:
        """The percepts the run starts from (a plan may have no motion plan)."""
        if self.motions and self.motions[0].steps:
            return self.motions[0].steps[0].state.percepts
        return initial_percepts(self.problem)


@click.command("plot")
@click.argument("source", metavar="SCENARIO|TRACE")
@click.option(
    "-o",
    "--output",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="The picture to write (.png, .svg or .pdf); default NAME.png, or "
    "NAME-series.png with --series.",
)
@plan_options
@click.option(
    "--compare",
    multiple=True,
    metavar="'(SKILL ENTITY ...) ...'",
    help="Also draw this intention set (the first is primary), simulated from "
    "the initial state (repeatable).",
)
@click.option(
    "--series",
    is_flag=True,
    help="Draw veracities, controls and utility over time instead.",
)
@click.option(
    "--animate",
    "animation",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    metavar="OUT.gif",
    help="Also write an animated GIF of the run.",
)
@click.option(
    "--samples",
    type=click.IntRange(1, 10_000),
    default=None,
    metavar="N",
    help="Also draw N sampled futures of the plan (a fan), seeded by plan-seed, "
    "with the plan-*-noise settings and the knowledge's distributions.",
)
@set_option
@json_option
def plot_command(
    source: str,
    output: Path | None,
    plan_path: Path | None,
    rank: int,
    compare: tuple[str, ...],
    series: bool,
    animation: Path | None,
    samples: int | None,
    sets: tuple[str, ...],
    as_json: bool,
) -> int:
    """Draw SCENARIO's best plan, a saved --plan, or a TRACE, in the world frame.

    Exit 0 when the pictures are written, 1 when there is no plan to draw,
    2 on bad input.
    """
    if samples is not None and (series or plan_path or source.endswith(".jsonl")):
        raise click.UsageError(
            "--samples draws the sampled futures of a planned SCENARIO's picture: "
            "leave out --series, --plan and a TRACE"
        )
    _check_destinations(output, animation)  # before any work
    drawing = _drawing(source, sets, plan_path, rank)
    name = drawing.problem.name
    output = output or Path(f"{name}-series.png" if series else f"{name}.png")
    read = [f.path for f in drawing.problem.files] + [Path(source)]
    refuse_inputs([output, animation], [*read, *([plan_path] if plan_path else [])])
    declared = declared_positions(drawing.problem)
    if samples is not None and declared:
        raise PugScenarioError(
            f"cannot draw sampled futures of {name}: --samples draws them in the "
            "rover's egocentric picture, and this scenario is drawn by its "
            "(positions ...) declaration, which does not draw them yet: leave "
            "out --samples"
        )
    world = world_of(drawing.first, scene=not series and not declared)
    runs = [place_run(world, drawing.label, drawing.motions)]
    runs += [_compare_run(drawing.problem, world, text) for text in compare]
    if animation is not None:
        _check_animation(drawing, declared)
    fan: tuple[Run, ...] = ()
    if samples is not None and drawing.plan is not None:
        fan = sampled_runs(drawing.problem, world, drawing.plan, samples)
    before = present([output, animation])
    files = draw_files(drawing, world, runs, output, series, animation, fan)
    for item in files:
        say_wrote(item["path"], item["kind"], Path(item["path"]) in before)
    if as_json:
        emit_json(
            {
                "scenario": name,
                "source": source,
                "runs": [run_json(run) for run in runs],
                "files": files,
                **({"samples": [run_json(run) for run in fan]} if fan else {}),
            },
            drawing.problem,
        )
    else:
        for run in runs:
            click.echo(run_summary(run))
        if fan:
            hit = sum(1 for run in fan if run.collisions)
            click.echo(
                f"{count(len(fan), 'sampled future')} drawn, {hit} with a collision"
            )
    return 0


def _check_destinations(output: Path | None, animation: Path | None) -> None:
    from pugu.plots.save import picture_format

    if output is not None:
        picture_format(output)
    if animation is not None and animation.suffix.lower() != ".gif":
        raise PugError(f"cannot animate to {animation}: expected a name ending in .gif")
    refuse_inputs([output, animation], [])  # a folder, not a device, ...


def _check_animation(drawing: Drawing, declared: dict[str, PositionDef]) -> None:
    """An animation is of the rover's egocentric scene: fail early, saying so."""
    try:
        world_of(drawing.first)  # a scene to animate
    except PugScenarioError:
        if not declared:
            raise
        raise PugScenarioError(
            "cannot animate this scenario: --animate draws the rover's egocentric "
            "scene (a robot and percepts with ^distance and ^angle), and this one "
            "is placed by its (positions ...) declaration: leave out --animate"
        ) from None


def _drawing(
    source: str, sets: tuple[str, ...], plan_path: Path | None, rank: int
) -> Drawing:
    if source.endswith(".jsonl"):
        if sets or plan_path is not None:
            raise click.UsageError(
                "a TRACE carries its own settings and run: leave out --set and --plan"
            )
        problem, saved = read_trace(Path(source))
        replayed = replay(problem, saved.motions)
        check_replay(saved, replayed, strict=True)
        label = Path(source).name
    elif plan_path is not None:
        problem = load(source, sets)
        saved = read_plan(plan_path, problem, rank)
        replayed = replay(problem, saved.motions)
        for note in (*saved.notes, *check_replay(saved, replayed, strict=False)):
            click.echo(note, err=True)
        label = f"{plan_path.name} plan {rank}"
    else:
        problem = load(source, sets)
        result = plan_task(problem)
        if not result.plans:
            raise NothingToDraw(
                f"no plan to draw: planning {problem.name} ended with status "
                f"{result.status.value}"
            )
        motions = motions_of(problem, result.plans[0])
        label = _plan_label("plan 1", motions)
        return Drawing(problem, label, motions, result.plans[0])
    motions = tuple(
        Motion(intentions_label(r.motion.intentions), r.motion.target, r.steps)
        for r in replayed
    )
    return Drawing(problem, _plan_label(label, motions), motions)


def _plan_label(label: str, motions: tuple[Motion, ...]) -> str:
    if not motions:
        return f"{label} (no motion plan: the goals hold at the start)"
    return f"{label} {motions[0].label}" if len(motions) == 1 else label


def _compare_run(problem: Problem, world: World, text: str) -> Run:
    intentions = parse_intention_set(text, problem)
    target = primary_target(problem, intentions[0])
    steps = tuple(trajectory(problem, initial_percepts(problem), intentions, target))
    label = intentions_label(intentions)
    return place_run(world, label, [Motion(label, target, steps)])


def parse_intention_set(text: str, problem: Problem) -> tuple[Intention, ...]:
    """``"(move-to R1 O3)(avoid-on-left R1 O1)"`` as intentions, the first primary."""
    forms = read_text(text, "<intentions>").forms
    if not forms:
        raise PugScenarioError(
            f"bad intention set {text!r}: expected (SKILL ENTITY ...) forms"
        )
    intentions: list[Intention] = []
    for form in forms:
        if not isinstance(form, SList) or not all(
            isinstance(item, SAtom) for item in form.items
        ):
            raise PugScenarioError(
                f"bad intention set {text!r}: expected (SKILL ENTITY ...) forms "
                "such as (move-to R1 O3)(avoid-on-left R1 O1)"
            )
        words = " ".join(item.text for item in form.items if isinstance(item, SAtom))
        intentions.append(parse_intention(f"({words})", problem.kb))
    return tuple(intentions)


def draw_files(
    drawing: Drawing,
    world: World,
    runs: list[Run],
    output: Path,
    series: bool,
    animation: Path | None,
    fan: Sequence[Run] = (),
) -> list[dict[str, Any]]:
    """Draw and write the pictures; what was written, for the report.

    `fan` are sampled futures drawn under the runs (``--samples``).
    """
    from pugu.plots.figure import draw_trajectory
    from pugu.plots.save import save_figure
    from pugu.plots.series import draw_compared_series, draw_series
    from pugu.plots.world import series_beliefs

    problem = drawing.problem
    title = f"{problem.name}: {drawing.label}"
    declared = declared_positions(problem)
    if series and len(runs) > 1:
        beliefs = series_beliefs(problem, drawing.motions)
        save_figure(draw_compared_series(runs, beliefs, title), output)
    elif series:
        beliefs = series_beliefs(problem, drawing.motions)
        save_figure(draw_series(runs[0], beliefs, title), output)
    elif declared:
        save_figure(_positions_figure(drawing, runs, declared, title), output)
    else:
        save_figure(draw_trajectory(world, runs, title, fan), output)
    files: list[dict[str, Any]] = [
        {"path": str(output), "kind": "series" if series else "trajectory"}
    ]
    if animation is not None:
        from pugu.plots.animate import animate_run  # only --animate needs it

        frames = animate_run(world, runs[0], animation, title)
        files.append({"path": str(animation), "kind": "animation", "frames": frames})
    return files


def _positions_figure(
    drawing: Drawing, runs: list[Run], declared: dict[str, PositionDef], title: str
) -> Any:
    """The world-frame picture of a domain that declares its positions."""
    from pugu.plots.positions_figure import draw_positions

    placed = [
        place_positions(
            declared,
            run.label,
            [(s.label, s.steps) for s in run.segments],
            drawing.first,
        )
        for run in runs
    ]
    if not placed[0].entities:
        kinds = ", ".join(declared)
        raise PugScenarioError(
            f"nothing to draw in a world frame: no percept of the types whose "
            f"positions are declared ({kinds}) has numbers at its declared "
            "attributes; --series still draws the run over time"
        )
    return draw_positions(placed, list(declared), title)


def run_json(run: Run) -> dict[str, Any]:
    """A drawn run: its motion plans, states, utility and collisions."""
    return {
        "label": run.label,
        "motion_plans": [s.label for s in run.segments],
        "states": run.states,
        "utility": run.utility,
        "collisions": list(run.collisions),
    }


def run_summary(run: Run) -> str:
    """One line on a drawn run."""
    hits = ", ".join(run.collisions)
    return (
        f"{run.label}: {count(len(run.segments), 'motion plan')}, {run.states} states, "
        f"utility {run.utility:g}, " + (f"hits {hits}" if hits else "no collision")
    )
