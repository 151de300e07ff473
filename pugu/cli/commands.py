"""The registry of commands, in the order ``pugu --help`` lists them."""

from __future__ import annotations

import click

COMMANDS: list[click.Command] = []
