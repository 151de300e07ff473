"""Median timings of one pugu tree, as JSON: for comparing two versions of the code.

Uses only pugu functions that existed before issue 7, so it runs against an
older tree as well. Export both trees and run from outside the checkout::

    git archive d7b7ed1 pugu | tar -x -C /tmp/before
    git archive HEAD pugu | tar -x -C /tmp/after
    cd /tmp
    export PY=$REPO/.venv/bin/python
    PYTHONPATH=/tmp/before:$REPO $PY -m benchmarks.snapshot > before.json
    PYTHONPATH=/tmp/after:$REPO $PY -m benchmarks.snapshot > after.json

``PYTHONPATH`` puts the chosen ``pugu`` first and ``$REPO`` (the checkout)
provides ``benchmarks``. Run from the checkout, ``-m`` would put it first
on ``sys.path`` and import its own ``pugu`` whatever ``PYTHONPATH`` says;
the tree imported is printed on standard error. Run the two alternately on
a shared machine and compare medians. A tree from before the rename of
issue 16 (``pugu/infer.py``, ``pugu/simulate.py``) needs two shim modules
in its ``pugu/``: ``inference.py`` re-exporting `pugu.infer` with
``closure(kb, percepts, settings)`` as ``infer(..., reference=True)``, and
``simulation.py`` re-exporting `pugu.simulate` (docs/performance.md, "Two
tiers").
"""

from __future__ import annotations

import json
import sys
from functools import partial

from benchmarks import inference, planning, scenes, simulation
from benchmarks.timing import median_seconds


def snapshot() -> dict[str, float]:
    """Seconds per state (simulation) or per call (inference, planning)."""
    found: dict[str, float] = {}
    for case in simulation.cases():
        steps = len(simulation.ours(case))
        found[f"simulation {case.name}"] = (
            median_seconds(partial(simulation.ours, case), 7) / steps
        )
    problem = scenes.rover_problem()
    for size in inference.SIZES:
        percepts = scenes.scene(size)
        rounds = 5 if size < 10_000 else 3
        found[f"inference {size}"] = median_seconds(
            partial(inference.ours, problem, percepts), rounds
        )
    for row in planning.scenarios(7):
        found[f"plan {row.name}"] = row.seconds
        found[f"load and plan {row.name}"] = row.load_and_plan
    for row in planning.selection((2, 4, 6), 3):
        found[f"plan selection {row.name}"] = row.seconds
    return found


if __name__ == "__main__":
    import pugu

    print(f"pugu from {pugu.__file__}", file=sys.stderr)
    json.dump(snapshot(), sys.stdout, indent=1, sort_keys=True)
    print()
