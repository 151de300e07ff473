"""Start-up: a command imports what it uses and nothing else (issue 17).

Each check runs in a fresh interpreter and reads its `sys.modules`, so
what other tests imported does not hide an import.
"""

from __future__ import annotations

import json
import subprocess
import sys

HEAVY = ("matplotlib", "rich", "dask", "distributed", "jsonschema", "numpy", "PIL")
"""Third-party packages a planning command must not load."""

FACES = ("pugu.plots", "pugu.sweep", "pugu.explain", "pugu.execution", "pugu.world")
"""pugu's faces that `pugu plan` does not use."""

ENGINES = (
    "pugu.expr",
    "pugu.kb",
    "pugu.mind",
    "pugu.fast",
    "pugu.inference",
    "pugu.task",
)
"""Layers above the base (errors, spans): `pugu --version` needs none."""


def loaded(code: str) -> list[str]:
    """The modules loaded after running `code` in a fresh interpreter."""
    script = (
        "import contextlib, io, json, sys\n"
        f"{code}\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=True
    )
    found: list[str] = json.loads(done.stdout.splitlines()[-1])
    return found


def _under(modules: list[str], prefixes: tuple[str, ...]) -> list[str]:
    return [
        m for m in modules if any(m == p or m.startswith(p + ".") for p in prefixes)
    ]


def test_importing_pugu_imports_no_part_of_it() -> None:
    modules = loaded("import pugu")
    assert [m for m in modules if m.startswith("pugu")] == ["pugu"]


def test_the_api_names_are_imported_on_first_use() -> None:
    listed = loaded("import pugu\nassert 'plan' in dir(pugu)")
    assert [m for m in listed if m.startswith("pugu")] == ["pugu"]
    modules = loaded("import pugu\nassert callable(pugu.plan)")
    assert "pugu.api" in modules and "pugu.task" in modules


def after_command(*args: str) -> list[str]:
    """The modules loaded after ``pugu ARGS`` ran (exit 0) in a fresh interpreter."""
    return loaded(
        "from pugu.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        f"    assert main({list(args)!r}) == 0"
    )


def test_the_version_needs_no_engine() -> None:
    modules = after_command("--version")
    assert _under(modules, ENGINES) == []
    assert _under(modules, HEAVY) == []


def test_plan_loads_no_plots_sweeps_explanations_or_heavy_packages() -> None:
    modules = after_command("plan", "rover/navigation")
    assert _under(modules, HEAVY) == []
    assert _under(modules, FACES) == []
    assert [m for m in modules if m.startswith("pugu.cli.")] == [
        "pugu.cli.commands",
        "pugu.cli.exits",
        "pugu.cli.options",
        "pugu.cli.plan",
        "pugu.cli.signals",
        "pugu.cli.tracing",
    ]
