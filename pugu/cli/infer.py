"""``pugu infer SCENARIO``: the belief closure of a scenario's initial state."""

from __future__ import annotations

import click
from rich.console import Console
from rich.table import Table

from pugu.cli.options import (
    emit_json,
    inputs,
    json_option,
    load,
    quiet_option,
    set_option,
)
from pugu.inference import infer
from pugu.mind.semantics import satisfied
from pugu.mind.state import State
from pugu.processing import initial_percepts


@click.command("infer")
@click.argument("scenario")
@set_option
@quiet_option
@json_option
def infer_command(
    scenario: str, sets: tuple[str, ...], as_json: bool, quiet: bool
) -> int:
    """Print the beliefs inferred from SCENARIO's percepts (exit 0; 2 on bad input)."""
    problem = load(scenario, sets, quiet)
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    if as_json:
        emit_json(
            {
                "scenario": problem.name,
                "inputs": inputs(problem),
                "percepts": [p.to_json() for p in state.percepts.items],
                "beliefs": [b.to_json() for b in state.beliefs],
            },
            problem,
        )
    else:
        _print_beliefs(state, problem.settings.satisfaction_threshold)
    return 0


def _print_beliefs(state: State, threshold: float) -> None:
    table = Table(title="beliefs", show_lines=False)
    for column in ("belief", "veracity", "satisfied", "attributes"):
        table.add_column(column)
    for belief in state.beliefs:
        attrs = " ".join(
            f"^{k} {v:.6g}" if isinstance(v, float) else f"^{k} {v}"
            for k, v in belief.attrs
        )
        table.add_row(
            belief.text(),
            f"{belief.veracity:.4f}",
            "yes" if satisfied(belief.veracity, threshold) else "",
            attrs,
        )
    Console(highlight=False).print(table)
