"""``pugu demo``: the paper's four rover scenarios, planned, printed and drawn.

Each scenario (navigation, obstacles, delivery, selection) is planned; every
ranked plan is printed as the paper's Table 3, then one summary line (plans,
motion plans and states of the best plan, its average utility, the planning
CPU time). The folder ``-o/--output`` (also spelled ``--out``, as before;
default ``pugu-demo``) receives, for each scenario NAME:

* ``NAME.txt``: the Table 3 renderings;
* ``NAME.png``: the best plan in the world frame, one colour per motion plan;
* ``NAME-series.png``: veracities, the state attributes that change, controls
  and utility over time;

and also ``obstacles-compare.png`` (the paper's Figure 1a against 1b: the
planned motion plan against ``(move-to R1 O3)`` alone),
``selection-compare.png`` (the two ranked plans together) and
``obstacles.gif`` (an animation of the obstacle run). Every file is written
atomically and named on stderr (``wrote pugu-demo/navigation.png
(trajectory)``). A spinner shows progress only when stderr is a terminal.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import click
from rich.console import Console

from pugu.cli.options import emit_json, inputs, json_option, load
from pugu.cli.plot import parse_intention_set
from pugu.cli.replay import primary_target
from pugu.cli.written import present, say_wrote
from pugu.errors import PugError
from pugu.files import write_atomic
from pugu.kb.load import Problem
from pugu.plans import PlanResult, PlanStatus
from pugu.plots.world import Motion, Run, World, motions_of, place_run, world_of
from pugu.processing import initial_percepts
from pugu.simulation import trajectory
from pugu.task import plan_task
from pugu.trace.render import count, plan_heading, render_plan

SCENARIOS = ("navigation", "obstacles", "delivery", "selection")
"""The paper's section 5 scenarios, in its order."""

FIGURE_1B = {"obstacles": "(move-to R1 O3)"}
"""Intention sets drawn against a scenario's plan, as in the paper's Figure 1."""

ANIMATED = ("obstacles",)


@dataclass(frozen=True, slots=True)
class _Planned:
    """One scenario planned: the problem, the result, its Table 3 text."""

    name: str
    problem: Problem
    result: PlanResult
    tables: str


@click.command("demo")
@click.option(
    "-o",
    "--output",
    "--out",
    "out",
    type=click.Path(file_okay=False, path_type=Path),
    default=Path("pugu-demo"),
    show_default=True,
    help="The folder to write the pictures and tables into.",
)
@json_option
def demo_command(out: Path, as_json: bool) -> int:
    """Plan, print and draw the paper's four rover scenarios.

    Exit 0 when every scenario is solved, 1 otherwise, 2 when the folder
    cannot be written.
    """
    _make_folder(out)
    progress = Console(stderr=True)
    planned: list[_Planned] = []
    files: list[dict[str, Any]] = []
    before = _existing(out)
    for name in SCENARIOS:
        with _status(progress, f"planning rover/{name}"):
            item = _plan(name)
        planned.append(item)
        if not as_json:
            click.echo(f"== rover/{name} ==")
            click.echo(item.tables)
            click.echo(_summary(item))
            click.echo("")
        with _status(progress, f"drawing rover/{name}"):
            drawn = _draw(item, out)
        for entry in drawn:
            say_wrote(entry["path"], entry["kind"], Path(entry["path"]) in before)
        files += drawn
    if as_json:
        emit_json(
            {
                "out": str(out),
                "scenarios": [_scenario_json(item) for item in planned],
                "files": files,
            }
        )
    else:
        click.echo(f"{len(files)} files in {out}")
    solved = all(p.result.status is PlanStatus.SOLVED for p in planned)
    return 0 if solved else 1


def _existing(out: Path) -> frozenset[Path]:
    """The files in the folder before the demo writes (to say which it replaced)."""
    try:
        return present(out.iterdir())
    except OSError:  # a folder that can be written but not listed
        return frozenset()


def _make_folder(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise PugError(f"cannot write to {out}: {error.strerror}") from None


@contextlib.contextmanager
def _status(console: Console, text: str) -> Iterator[None]:
    """A spinner with `text` on a terminal; nothing when stderr is piped."""
    if not console.is_terminal:
        yield
        return
    with console.status(text):
        yield


def _plan(name: str) -> _Planned:
    problem = load(f"rover/{name}", ())
    result = plan_task(problem)
    threshold = problem.settings.satisfaction_threshold
    blocks = [
        f"{plan_heading(plan, rank)}\n{render_plan(plan, threshold)}"
        for rank, plan in enumerate(result.plans, 1)
    ]
    tables = "\n\n".join(blocks) if blocks else f"no plan ({result.status.value})"
    return _Planned(name, problem, result, tables)


def _summary(item: _Planned) -> str:
    result = item.result
    best = result.plans[0] if result.plans else None
    counts = (
        f"{count(len(best.motion_plans), 'motion plan')}, {best.steps} states, "
        f"average utility {best.average_utility:.4f}"
        if best
        else "no plan"
    )
    return (
        f"{item.name}: {result.status.value}, {count(len(result.plans), 'plan')}; "
        f"best: {counts}; {result.stats.seconds:.2f} s"
    )


def _draw(item: _Planned, out: Path) -> list[dict[str, Any]]:
    """Write the scenario's table, pictures and animation; what was written."""
    from pugu.plots.animate import animate_run
    from pugu.plots.save import save_figure

    text_path = out / f"{item.name}.txt"
    write_atomic(text_path, item.tables + "\n")
    files: list[dict[str, Any]] = [{"path": str(text_path), "kind": "table"}]
    if not item.result.plans or not item.result.plans[0].motion_plans:
        return files
    motions = motions_of(item.problem, item.result.plans[0])
    world = world_of(motions[0].steps[0].state.percepts)
    best = place_run(world, "plan 1", motions)
    title = f"rover/{item.name}: plan 1 of {len(item.result.plans)}"
    for file_name, kind, draw in _pictures(item, world, motions, best, title):
        save_figure(draw(), out / file_name)  # one figure in memory at a time
        files.append({"path": str(out / file_name), "kind": kind})
    if item.name in ANIMATED:
        path = out / f"{item.name}.gif"
        frames = animate_run(world, best, path, title)
        files.append({"path": str(path), "kind": "animation", "frames": frames})
    return files


def _pictures(
    item: _Planned, world: World, motions: tuple[Motion, ...], best: Run, title: str
) -> list[tuple[str, str, Callable[[], Any]]]:
    """The scenario's pictures: file name, kind, and how to draw each."""
    from pugu.plots.figure import draw_trajectory
    from pugu.plots.series import draw_series
    from pugu.plots.world import series_beliefs

    name = item.name
    beliefs = series_beliefs(item.problem, motions)
    pictures: list[tuple[str, str, Callable[[], Any]]] = [
        (f"{name}.png", "trajectory", lambda: draw_trajectory(world, [best], title)),
        (f"{name}-series.png", "series", lambda: draw_series(best, beliefs, title)),
    ]
    others = _compared(item, world, motions)
    if len(others) > 1:
        against = (
            f"the planned motion plan against {FIGURE_1B[name]} alone"
            if name in FIGURE_1B
            else "the ranked plans"
        )
        compare_title = f"rover/{name}: {against}"
        pictures.append(
            (
                f"{name}-compare.png",
                "compare",
                lambda: draw_trajectory(world, others, compare_title),
            )
        )
    return pictures


def _compared(item: _Planned, world: World, motions: tuple[Motion, ...]) -> list[Run]:
    """Runs to draw together: Figure 1a against 1b, or the ranked plans."""
    problem, plans = item.problem, item.result.plans
    text = FIGURE_1B.get(item.name)
    if text is None:
        return [
            place_run(
                world,
                f"plan {rank} (average utility {plan.average_utility:.4f})",
                motions if rank == 1 else motions_of(problem, plan),
            )
            for rank, plan in enumerate(plans, 1)
        ]
    intentions = parse_intention_set(text, problem)
    target = primary_target(problem, intentions[0])
    steps = tuple(trajectory(problem, initial_percepts(problem), intentions, target))
    return [
        place_run(world, "planned (Figure 1a)", motions),
        place_run(world, f"{text} alone (Figure 1b)", [Motion(text, target, steps)]),
    ]


def _scenario_json(item: _Planned) -> dict[str, Any]:
    result = item.result
    return {
        "scenario": item.name,
        "inputs": inputs(item.problem),
        "status": result.status.value,
        "plans": [
            {
                "rank": rank,
                "average_utility": plan.average_utility,
                "utility": plan.utility,
                "steps": plan.steps,
                "motion_plans": [
                    "".join(i.text() for i in m.intentions) for m in plan.motion_plans
                ],
            }
            for rank, plan in enumerate(result.plans, 1)
        ],
        "seconds": result.stats.seconds,
    }
