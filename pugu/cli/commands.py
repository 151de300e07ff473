"""The registry of commands, in the order ``pugu --help`` lists them."""

from __future__ import annotations

import click

from pugu.cli.check import check_command
from pugu.cli.demo import demo_command
from pugu.cli.evaluate import evaluate_command
from pugu.cli.explain import explain_command
from pugu.cli.fmt import fmt_command
from pugu.cli.infer import infer_command
from pugu.cli.listing import list_command
from pugu.cli.plan import plan_command
from pugu.cli.plot import plot_command
from pugu.cli.run import run_command
from pugu.cli.simulate import simulate_command
from pugu.cli.sweep import sweep_command

COMMANDS: list[click.Command] = [
    check_command,
    fmt_command,
    infer_command,
    simulate_command,
    plan_command,
    run_command,
    evaluate_command,
    explain_command,
    plot_command,
    demo_command,
    list_command,
    sweep_command,
]
