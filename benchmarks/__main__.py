"""Run the benchmark suite: ``.venv/bin/python -m benchmarks [--quick] [--only NAME]``.

Prints Markdown tables (the ones in docs/performance.md): simulation
overhead, inference scaling, pugu against CLIPS, planning, task planning
on discrete and mixed problems, and start-up
(whole commands as processes). Every
comparison is checked for equal results before it is timed, and its ratios
are measured in the same run (see `benchmarks.timing`).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from collections.abc import Callable

from benchmarks import (
    clips_rules,
    clutter,
    inference,
    planning,
    simulation,
    startup,
    tasks,
)

SECTIONS = (
    "simulation",
    "inference",
    "clips",
    "planning",
    "tasks",
    "startup",
    "scenes",
)


def machine() -> str:
    """The machine, Python and load, for the record."""
    model = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as info:
            for line in info:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    return (
        f"{model}, {os.cpu_count()} CPUs, {platform.system()} {platform.release()}, "
        f"Python {platform.python_version()}; load average at start {load}"
    )


def table(header: list[str], rows: list[list[str]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for row in rows]
    return "\n".join(lines)


def ms(seconds: float) -> str:
    """Seconds as milliseconds with three significant places."""
    value = seconds * 1e3
    return (
        f"{value:.3f}"
        if value < 1
        else f"{value:.2f}"
        if value < 100
        else f"{value:.0f}"
    )


def show_simulation(rounds: int) -> str:
    """The simulation-overhead tables: against by_hand.py, and the fair baselines."""
    results = simulation.run(rounds)
    old = [
        [
            r.name,
            str(r.steps),
            ms(r.timing.seconds[0]),
            ms(r.timing.seconds[3]),
            f"{r.timing.seconds[3] / r.steps * 1e6:.1f}",
            f"**{r.timing.ratios[3]:.2f}**",
        ]
        for r in results
    ]
    fair = [
        [
            r.name,
            str(r.steps),
            ms(r.timing.seconds[1]),
            f"{r.timing.ratios[1]:.2f}",
            ms(r.timing.seconds[2]),
            f"{r.timing.ratios[2]:.2f}",
            ms(r.timing.seconds[3]),
            f"**{r.timing.ratio(3, 1):.2f}**",
            ms(r.timing.seconds[4]),
            f"**{r.timing.ratio(4, 2):.2f}**",
        ]
        for r in results
    ]
    header = [
        "trajectory",
        "states",
        "by hand ms",
        "pugu ms",
        "pugu µs/state",
        "pugu / hand",
    ]
    fair_header = [
        "trajectory",
        "states",
        "tuned ms",
        "tuned / by hand",
        "summary ms",
        "summary / by hand",
        "pugu trajectory ms",
        "trajectory / tuned",
        "pugu simulate ms",
        "simulate / summary",
    ]
    return (
        "### Simulation overhead (against by_hand.py, the reference of the tuning)"
        + "\n\n"
        + table(header, old)
        + "\n\n### Simulation against the fair baselines\n\n"
        + table(fair_header, fair)
    )


def show_inference(rounds: int, sizes: tuple[int, ...]) -> str:
    """The inference-scaling table."""
    rows = []
    for r in inference.run(sizes, rounds):
        t = r.timing
        reference = (
            f"{ms(t.seconds[3])} ({t.ratios[3]:.1f}x)" if len(t.seconds) > 3 else "-"
        )
        rows.append(
            [
                f"{r.objects:,}",
                f"{r.beliefs:,}",
                ms(t.seconds[0]),
                ms(t.seconds[1]),
                f"{t.seconds[1] / r.beliefs * 1e6:.2f}",
                f"{t.seconds[1] / r.objects * 1e6:.2f}",
                f"**{t.ratios[1]:.2f}**",
                ms(t.seconds[2]),
                f"**{t.ratio(1, 2):.2f}**",
                reference,
            ]
        )
    header = [
        "objects",
        "beliefs",
        "by hand ms",
        "pugu ms",
        "pugu µs/belief",
        "pugu µs/object",
        "pugu / hand",
        "tuples ms",
        "pugu / tuples",
        "reference matcher ms (/ hand)",
    ]
    return "### Inference scaling\n\n" + table(header, rows)


def show_clips(rounds: int, sizes: tuple[int, ...]) -> str:
    """The table against CLIPS."""
    if not clips_rules.AVAILABLE:
        return "### Against CLIPS\n\nclipspy is not installed: skipped."
    rows = [
        [
            f"{r.objects:,}",
            f"{r.beliefs:,}",
            ms(r.timing.seconds[0]),
            ms(r.rules_only),
            ms(r.timing.seconds[1]),
            f"**{r.timing.ratios[1]:.3f}**",
            f"{r.timing.seconds[1] / r.rules_only:.2f}",
        ]
        for r in clips_rules.run(sizes, rounds)
    ]
    header = [
        "objects",
        "beliefs",
        "CLIPS ms (assert, run, read)",
        "CLIPS ms (run only)",
        "pugu ms",
        "pugu / CLIPS",
        "pugu / CLIPS run only",
    ]
    return "### Against CLIPS (clipspy)\n\n" + table(header, rows)


def show_planning(rounds: int, quick: bool) -> str:
    """The two planning tables."""

    def line(r: planning.Row) -> list[str]:
        s = r.result.stats
        return [
            r.name,
            ms(r.seconds),
            ms(r.load_and_plan),
            r.result.status.value,
            str(len(r.result.plans)),
            str(s.nodes),
            str(s.simulations),
            str(s.simulated_states),
            f"{r.seconds / s.simulated_states * 1e6:.0f}",
        ]

    header = [
        "problem",
        "plan ms",
        "load + plan ms",
        "status",
        "plans",
        "nodes",
        "simulations",
        "simulated states",
        "µs/state",
    ]
    counts = (2, 4) if quick else planning.SENSORS
    selection = planning.selection(counts, max(3, rounds - 2))
    time_k, state_k = planning.growth(counts, selection)
    return (
        "### Planning: the paper's scenarios\n\n"
        + table(header, [line(r) for r in planning.scenarios(rounds)])
        + "\n\n### Planning: plan selection with more sensors\n\n"
        + table(header, [line(r) for r in selection])
        + f"\n\nGrowth law, {counts[0]} to {counts[-1]} sensors (least-squares"
        + f" fit on log-log): plan time ~ N^{time_k:.2f}, µs/state ~ N^{state_k:.2f}"
    )


def show_tasks() -> str:
    """Discrete and mixed task planning against independent optima, per mode."""
    return (
        "### Task planning: discrete and mixed problems (issue 19)\n\n"
        + table(tasks.HEADER, tasks.rows(tasks.run()))
        + "\n\nLength and optimum count actions (motion plans); the optimum of"
        + " a blocks or gripper problem is breadth first in benchmarks/strips.py,"
        + " and replay checks the best plan there. A waypoints problem's"
        + " reference is the best goal order's average utility, by brute force"
        + " with pugu's own simulation (benchmarks/orders.py)."
    )


def show_startup(rounds: int) -> str:
    """The start-up table: whole commands' CPU time beside ``import click``."""
    rows = [
        [r.name, ms(r.seconds), ms(r.baseline), f"**{r.ratio:.2f}**"]
        for r in startup.run(rounds)
    ]
    header = ["command", "CPU ms", "`import click` ms", "/ `import click`"]
    return "### Start-up: whole commands\n\n" + table(header, rows)


def show_scenes(rounds: int, quick: bool) -> str:
    """Wide scenes (far objects) and cluttered fields (peak memory)."""
    sizes = clutter.PADDING[:3] if quick else clutter.PADDING
    padded = [
        [
            f"{r.objects:,}",
            ms(r.seconds),
            f"**{r.ratio:.1f}**",
            "-" if r.scalar is None else ms(r.scalar),
            str(r.states),
            "-" if r.per_object_state is None else f"{r.per_object_state * 1e6:.2f}",
        ]
        for r in clutter.padded_rows(sizes, rounds)
    ]
    memory = [
        [
            r.name,
            "unbounded" if r.kept == clutter.KEPT[-1] else str(r.kept),
            f"{r.peak_mib:.0f}",
            f"{r.plan_ms:.0f}",
            r.status,
            f"{r.negative:g}",
        ]
        for r in clutter.memory_rows((1,) if quick else (1, 2, 3, 4, 5))
    ]
    return (
        "### Wide scenes: the obstacle scenario with far rocks\n\n"
        + table(
            [
                "far objects",
                "plan ms",
                "/ plain",
                "scalar loop ms",
                "simulated states",
                "µs per object per state",
            ],
            padded,
        )
        + "\n\n### Cluttered fields: peak memory of load and plan\n\n"
        + table(
            [
                "scene",
                "kept trajectories",
                "peak MiB",
                "plan ms",
                "status",
                "negative utility",
            ],
            memory,
        )
    )


def main(argv: list[str] | None = None) -> int:
    """Run the chosen sections and print their tables."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("--quick", action="store_true", help="fewer rounds and sizes")
    parser.add_argument("--only", choices=SECTIONS, action="append", help="a section")
    parser.add_argument("--rounds", type=int, default=None, help="rounds per timing")
    args = parser.parse_args(argv)
    rounds = args.rounds or (3 if args.quick else 7)
    sizes = (10, 100, 1_000) if args.quick else inference.SIZES
    runs: dict[str, Callable[[], str]] = {
        "simulation": lambda: show_simulation(rounds),
        "inference": lambda: show_inference(rounds, sizes),
        "clips": lambda: show_clips(rounds, sizes),
        "planning": lambda: show_planning(rounds, args.quick),
        "tasks": show_tasks,
        "startup": lambda: show_startup(rounds),
        "scenes": lambda: show_scenes(rounds, args.quick),
    }
    print(f"Machine: {machine()}\n")
    print(
        f"Command: python -m benchmarks {' '.join(argv or sys.argv[1:])}".rstrip()
        + "\n"
    )
    started = time.process_time()
    for name in args.only or SECTIONS:
        print(runs[name]() + "\n", flush=True)
    print(f"({time.process_time() - started:.0f} s of CPU time)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
