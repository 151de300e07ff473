"""``pugu explain TRACE``: why a planning run ended as it did, from its trace alone.

Exit 0 with the answers (also for an incomplete trace, which is said so);
1 when ``--why`` names a structure the trace holds nothing about; 2 when the
file is not a valid trace (``file:line: what is wrong``). The explanation
schema validator (``jsonschema``) loads only when this command runs.
"""

from __future__ import annotations

from pathlib import Path

import click
from rich.console import Console
from rich.text import Text

from pugu.cli.exits import EXIT_OK, EXIT_PROBLEMS
from pugu.cli.options import emit_json, json_option
from pugu.explain.about import about
from pugu.explain.answers import Explanation, explain
from pugu.explain.reading import read_trace
from pugu.explain.render import explanation_json, render_lines


@click.command("explain")
@click.argument("trace", type=click.Path(path_type=Path))
@click.option(
    "--why",
    "subject",
    default=None,
    metavar="'(STRUCTURE)'",
    help="Answer only about one intention or belief, e.g. '(avoid-on-left R1 O1)'.",
)
@json_option
def explain_command(trace: Path, subject: str | None, as_json: bool) -> int:
    """Explain the run that wrote TRACE (a --trace file).

    Why the top plan beat the others, why each supporting intention was
    added, why each subproblem exists and each skill was chosen, and why
    there is no plan when there is none.
    """
    explanation = explain(read_trace(trace))
    if subject is not None:
        narrowed = about(explanation, subject)
        if narrowed is None:
            click.echo(f"{trace}: the trace holds nothing about {subject}", err=True)
            return EXIT_PROBLEMS
        explanation = narrowed
    if as_json:
        emit_json(explanation_json(explanation))
    else:
        _print(explanation)
    return EXIT_OK


def _print(explanation: Explanation) -> None:
    console = Console(highlight=False, soft_wrap=True)
    for style, text in render_lines(explanation):
        console.print(Text(text, style=style))
