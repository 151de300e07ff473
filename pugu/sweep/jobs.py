"""Jobs: what one sweep cell computes, as plain functions over plain data.

A job takes a scenario (an absolute path or a shipped name such as
``rover/navigation``), the cell's ``--set`` overrides as ``(name, text)``
pairs and a seed, and returns a plain dict of results. Jobs are top-level
functions of plain arguments, so a process pool and a Dask worker can both
pickle a call to them by reference; a worker needs only the same pugu
installed. `run_cell` is what an executor runs: it times the job, adds the
pugu version and turns any error into an ``error`` outcome, so a failing
cell is recorded and never stops a sweep.

`JOBS` is the registry: the ``job`` a sweep file names is a key of it, and
adding a job is one entry. ``plan`` plans; ``run`` executes the best plan
once in a world, with the cell's seed for the noise (a sweep over seeds is
an evaluation, cell by cell).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

from pugu import __version__
from pugu.domains import resolve
from pugu.errors import PugError
from pugu.execution.worlds import run_in_world
from pugu.kb.load import load_problem, read_documents
from pugu.task import plan_task
from pugu.world.noise import parse_noise

Overrides = tuple[tuple[str, str], ...]
"""A cell's ``--set`` overrides: ``(name, value text)`` pairs sorted by name."""

Outcome = dict[str, Any]
"""What a job returns: the result fields of a store row (see `OUTCOME_FIELDS`)."""

Job = Callable[[str, Overrides, int], Outcome]

OUTCOME_FIELDS = (
    "status",
    "message",
    "plans",
    "average_utility",
    "steps",
    "success",
    "collisions",
    "inputs",
)
"""The keys every job's outcome has; `run_cell` adds ``seconds`` and the version."""


def plan_job(scenario: str, overrides: Overrides, seed: int) -> Outcome:
    """Task planning: the status, the plans found and the best plan's score.

    Planning is deterministic, so `seed` is unused; it is part of the cell
    for jobs that run in a noisy world. ``success`` and ``collisions`` are
    None: they belong to jobs that execute a plan.
    """
    del seed
    problem = load_problem(resolve(scenario), overrides)
    result = plan_task(problem)
    best = result.plans[0] if result.plans else None
    return {
        "status": result.status.value,
        "message": result.limit,
        "plans": len(result.plans),
        "average_utility": best.average_utility if best else None,
        "steps": best.steps if best else None,
        "success": None,
        "collisions": None,
        "inputs": [{"file": f.path.name, "sha256": f.sha256} for f in problem.files],
    }


EXECUTION_KEYS = ("noise", "world")
"""Overrides the ``run`` job reads itself (as ``pugu run --noise/--world``)."""


def run_job(scenario: str, overrides: Overrides, seed: int) -> Outcome:
    """One execution of the best plan in a world: success, collisions, cycles.

    The overrides ``world`` (default ``auto``, as ``pugu run``) and ``noise`` (a
    ``--noise`` value; default none) choose the world and its noise, drawn
    from `seed`; the others are settings and parameters. ``plans`` counts the
    plans made (the first and every replan), ``steps`` the cycles executed,
    ``status`` is ``success`` or ``failure``.
    """
    chosen = dict(pair for pair in overrides if pair[0] in EXECUTION_KEYS)
    rest = tuple(pair for pair in overrides if pair[0] not in EXECUTION_KEYS)
    problem = load_problem(resolve(scenario), rest)
    noise = parse_noise(chosen.get("noise"))
    result = run_in_world(problem, chosen.get("world", "auto"), noise=noise, seed=seed)
    return {
        "status": "success" if result.success else "failure",
        "message": None,
        "plans": 1 + result.replans,
        "average_utility": None,
        "steps": result.cycles,
        "success": 1.0 if result.success else 0.0,
        "collisions": result.collisions,
        "inputs": [{"file": f.path.name, "sha256": f.sha256} for f in problem.files],
    }


JOBS: dict[str, Job] = {
    "plan": plan_job,
    "run": run_job,
}
"""Every job a sweep file may name."""


def run_cell(job: str, scenario: str, overrides: Overrides, seed: int) -> Outcome:
    """Run one cell's job; an error becomes an outcome with status ``error``.

    A `PugError` keeps its located message. Any other exception is a bug in
    pugu, recorded as an internal error with its type, so that one bad cell
    of thousands is kept for inspection instead of ending the sweep.
    """
    started = time.perf_counter()
    try:
        outcome = JOBS[job](scenario, overrides, seed)
    except PugError as error:
        text = error.render() if error.span is not None else error.message
        outcome = _failure(text, scenario)
    except RecursionError:
        outcome = _failure(
            "input nested too deeply to process (resource limit)", scenario
        )
    except Exception as error:  # a bug in pugu: keep it in the row, go on
        outcome = _failure(
            f"internal error: {type(error).__name__}: {error} (this is a bug in "
            "pugu; please report it)",
            scenario,
        )
    outcome["seconds"] = time.perf_counter() - started
    outcome["pugu_version"] = __version__
    return outcome


def _failure(message: str, scenario: str) -> Outcome:
    outcome: Outcome = dict.fromkeys(OUTCOME_FIELDS)
    outcome.update(status="error", message=message, inputs=_inputs(scenario))
    return outcome


def _inputs(scenario: str) -> list[dict[str, str]]:
    """The hashes of the files a scenario reads, or none if they cannot be read."""
    try:
        files = read_documents(resolve(scenario))
    except (PugError, RecursionError):
        return []
    return [{"file": f.path.name, "sha256": f.sha256} for f in files]
