"""pugu's own packaging: the README's set-up installs without a warning.

`project.license` as a TOML table made setuptools print a deprecation
warning three times on every install (issue 24); the SPDX string form
needs setuptools 77 or later, which the build system requires.
"""

from __future__ import annotations

import re
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _pyproject() -> dict[str, object]:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))


def test_the_licence_is_an_spdx_expression_and_setuptools_can_read_it() -> None:
    data = _pyproject()
    project = data["project"]
    assert isinstance(project, dict)
    assert project["license"] == "MIT"
    classifiers = project.get("classifiers", [])
    assert not [c for c in classifiers if c.startswith("License ::")]
    system = data["build-system"]
    assert isinstance(system, dict)
    (setuptools,) = [r for r in system["requires"] if r.startswith("setuptools")]
    found = re.fullmatch(r"setuptools>=(\d+)(\.\d+)*", setuptools)
    assert found is not None and int(found.group(1)) >= 77


@pytest.mark.slow
def test_building_the_wheel_warns_of_nothing_deprecated(tmp_path: Path) -> None:
    # What ``pip install .`` runs (pip -v shows the build backend's output).
    done = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(ROOT), "--no-deps", "-v"]
        + ["-w", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    output = done.stdout + done.stderr
    assert done.returncode == 0, output[-3000:]
    assert "deprecat" not in output.lower()
    (wheel,) = tmp_path.glob("pugu-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        name = next(n for n in archive.namelist() if n.endswith("/METADATA"))
        metadata = archive.read(name).decode("utf-8")
    assert "License-Expression: MIT" in metadata.splitlines()
