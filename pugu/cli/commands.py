"""The registry of commands, in the order ``pugu --help`` lists them."""

from __future__ import annotations

import click

COMMANDS: list[click.Command] = []

from pugu.cli.infer import infer_command  # noqa: E402
from pugu.cli.plan import plan_command  # noqa: E402
from pugu.cli.simulate import simulate_command  # noqa: E402

COMMANDS += [infer_command, simulate_command, plan_command]

from pugu.cli.fmt import fmt_command  # noqa: E402

COMMANDS += [fmt_command]

from pugu.cli.check import check_command  # noqa: E402

COMMANDS += [check_command]
