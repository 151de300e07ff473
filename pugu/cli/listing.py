"""``pugu list``: the shipped domains, their knowledge files and scenarios.

Each entry is the name a command accepts (``rover/navigation``), its kind
(``knowledge`` for a domain's knowledge file, ``scenario`` for a file under
``scenarios/``), its file relative to the shipped domains folder, and the
description its opening comment gives. On a terminal the list is a table;
piped, it is plain text, one entry per line, with tab-separated fields.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import click
from rich.console import Console
from rich.table import Table

from pugu.cli.options import emit_json, json_option
from pugu.domains import DOMAINS_DIR, shipped_files


@dataclass(frozen=True, slots=True)
class Entry:
    """One shipped file as `pugu list` shows it."""

    name: str
    kind: str
    file: str
    description: str


@click.command("list")
@json_option
def list_command(as_json: bool) -> int:
    """List the shipped domains and scenarios, with what each one shows."""
    entries = shipped_entries()
    if as_json:
        emit_json(
            {
                "domains": sorted({e.name.split("/")[0] for e in entries}),
                "entries": [
                    {
                        "name": e.name,
                        "kind": e.kind,
                        "file": e.file,
                        "description": e.description,
                    }
                    for e in entries
                ],
            }
        )
        return 0
    console = Console(highlight=False)
    if console.is_terminal:
        table = Table("name", "kind", "description", box=None, padding=(0, 2, 0, 0))
        for entry in entries:
            table.add_row(entry.name, entry.kind, _first_sentence(entry.description))
        console.print(table)
    else:
        for entry in entries:
            click.echo(
                f"{entry.name}\t{entry.kind}\t{_first_sentence(entry.description)}"
            )
    return 0


def shipped_entries() -> list[Entry]:
    """Every shipped knowledge and scenario file, knowledge files first."""
    entries: list[Entry] = []
    for path in shipped_files():
        parts = path.relative_to(DOMAINS_DIR).parts
        if len(parts) == 2:
            kind = "knowledge"
        elif len(parts) == 3 and parts[1] == "scenarios":
            kind = "scenario"
        else:
            continue
        entries.append(
            Entry(
                name=f"{parts[0]}/{path.stem}",
                kind=kind,
                file="/".join(parts),
                description=opening_comment(path),
            )
        )
    return sorted(entries, key=lambda e: (e.name.split("/")[0], e.kind, e.name))


def opening_comment(path: Path) -> str:
    """The comment lines a file opens with, joined into one paragraph."""
    lines: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        text = line.strip()
        if not text.startswith(";"):
            break
        lines.append(text.lstrip(";").strip())
    return " ".join(line for line in lines if line)


def _first_sentence(text: str) -> str:
    end = text.find(". ")
    return text if end < 0 else text[: end + 1]
