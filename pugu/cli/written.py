"""``wrote PATH (KIND)``: what every command says of each file it writes.

A command that writes a file (a picture, a page, a trace, a table, a
results database, generated code) says so on standard error, one line a
file, once the file is in place: ``wrote obstacles.png (trajectory)``.
Standard output stays the command's report (or its ``--json`` object). A
file that was there before under that name is said to be replaced, so that
``pugu plot run.jsonl`` run over two traces of one scenario does not
overwrite the first picture unnoticed: ``wrote obstacles.png (trajectory;
replaced an earlier obstacles.png)``.

Entry points: `present` (before writing), `say_wrote` (after).
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

import click


def present(paths: Iterable[Path | None]) -> frozenset[Path]:
    """Which of `paths` name an existing file now (asked before writing)."""
    return frozenset(p for p in paths if p is not None and os.path.lexists(p))


def say_wrote(path: Path | str, kind: str, replaced: bool = False) -> None:
    """``wrote PATH (KIND)`` on standard error; `replaced`: over an earlier file."""
    earlier = f"; replaced an earlier {Path(path).name}" if replaced else ""
    click.echo(f"wrote {path} ({kind}{earlier})", err=True)
