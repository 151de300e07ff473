"""What a user waits for before any work: whole commands, as processes.

Each contender is a fresh process, timed by its CPU time (user + system,
from `os.wait4`), alternating round by round with the baseline `python -c
'import click'` (the floor every click command pays): `pugu --version`,
`pugu plan rover/navigation` and ``python -c 'import pugu'``. The ratio to
the baseline is the median of the per-round ratios, as in
`benchmarks.timing`. The commands run through this Python
(``python -m pugu``), so they measure the installed pugu this Python
imports.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

BASELINE = ("import click", [sys.executable, "-c", "import click"])

PUGU = [sys.executable, "-m", "pugu"]

COMMANDS = (
    ("import pugu", [sys.executable, "-c", "import pugu"]),
    ("pugu --version", [*PUGU, "--version"]),
    ("pugu plan rover/navigation", [*PUGU, "plan", "rover/navigation"]),
)
"""What every user waits for before any work."""


def working_commands(folder: Path) -> list[tuple[str, list[str]]]:
    """`pugu explain` on a 1 MB trace and `pugu plot`, writing into `folder`."""
    trace = folder / "selection.jsonl"
    subprocess.run(
        [*PUGU, "plan", "rover/selection", "--trace", str(trace)],
        stdout=subprocess.DEVNULL,
        check=True,
    )
    picture = str(folder / "obstacles.png")
    return [
        ("pugu explain (1 MB trace)", [*PUGU, "explain", str(trace)]),
        (
            "pugu plot rover/obstacles",
            [*PUGU, "plot", "rover/obstacles", "-o", picture],
        ),
    ]


@dataclass(frozen=True, slots=True)
class Row:
    """One command's median CPU seconds and its median ratio to the baseline."""

    name: str
    seconds: float
    baseline: float
    ratio: float


def cpu_seconds(argv: list[str]) -> float:
    """The CPU time (user + system) of one run of `argv`, its output discarded."""
    process = subprocess.Popen(
        argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    _, status, usage = os.wait4(process.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(f"{' '.join(argv)} failed")
    return usage.ru_utime + usage.ru_stime


def run(rounds: int) -> list[Row]:
    """Each command against the baseline, `rounds` alternating runs each."""
    with tempfile.TemporaryDirectory(prefix="pugu-startup-") as folder:
        return [
            _row(name, argv, rounds)
            for name, argv in [*COMMANDS, *working_commands(Path(folder))]
        ]


def _row(name: str, argv: list[str], rounds: int) -> Row:
    """`argv`'s medians against the baseline over `rounds` alternating runs."""
    cpu_seconds(argv)  # warm the file cache and the bytecode
    ours: list[float] = []
    base: list[float] = []
    for _ in range(rounds):
        base.append(cpu_seconds(BASELINE[1]))
        ours.append(cpu_seconds(argv))
    ratio = statistics.median(o / b for o, b in zip(ours, base, strict=True))
    return Row(name, statistics.median(ours), statistics.median(base), ratio)
