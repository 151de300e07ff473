"""The shipped domains, found as package data.

A shipped file is named ``DOMAIN/NAME`` (``rover/navigation`` is
``rover/scenarios/navigation.pug``, ``rover/rover`` the knowledge file); a
path that exists on disk always wins over a shipped name.
"""

from __future__ import annotations

from pathlib import Path

from pugu.errors import PugScenarioError
from pugu.lang.nearby import suggest

DOMAINS_DIR = Path(__file__).parent
"""This package's directory (what ``importlib.resources.files`` gives for it,
without importing ``importlib.resources``, its zip and temporary-file support
that an installed package's directory never needs)."""


def shipped_files() -> list[Path]:
    """Every ``.pug`` file shipped with pugu, sorted."""
    return sorted(DOMAINS_DIR.rglob("*.pug"))


def resolve(name: str) -> Path:
    """The file a command-line argument names: a path, or a shipped name."""
    path = Path(name)
    if path.exists():
        return path
    parts = name.removesuffix(".pug").split("/")
    if len(parts) == 2 and all(parts):
        domain, stem = parts
        for candidate in (
            DOMAINS_DIR / domain / "scenarios" / f"{stem}.pug",
            DOMAINS_DIR / domain / f"{stem}.pug",
        ):
            if candidate.is_file():
                return candidate
    names = [
        f"{p.parent.parent.name if p.parent.name == 'scenarios' else p.parent.name}/"
        f"{p.stem}"
        for p in shipped_files()
    ]
    raise PugScenarioError(
        f"no such file or shipped scenario: {name!r}; expected a path or one of "
        f"{', '.join(names)}{suggest(name.removesuffix('.pug'), names)}"
    )
