"""``pugu list``: the shipped domains and scenarios."""

from __future__ import annotations

import json

import pytest

from pugu.cli import main
from pugu.domains import DOMAINS_DIR, resolve


def test_list_json_names_every_shipped_scenario(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["list", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert "rover" in data["domains"]
    entries = {e["name"]: e for e in data["entries"]}
    for name in ("navigation", "obstacles", "delivery", "selection"):
        entry = entries[f"rover/{name}"]
        assert entry["kind"] == "scenario"
        assert entry["file"] == f"rover/scenarios/{name}.pug"
        assert "paper section 5" in entry["description"]
    assert entries["rover/rover"]["kind"] == "knowledge"
    assert entries["rover/rover"]["description"].startswith("The rover domain")


def test_every_listed_name_resolves_to_its_file(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["list", "--json"]) == 0
    for entry in json.loads(capsys.readouterr().out)["entries"]:
        assert resolve(entry["name"]) == DOMAINS_DIR / entry["file"]


def test_list_piped_is_plain_tab_separated_text(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "\x1b[" not in out  # no colour codes when not on a terminal
    rows = [line.split("\t") for line in out.splitlines()]
    assert all(len(row) == 3 for row in rows)
    by_name = {row[0]: row for row in rows}
    assert by_name["rover/obstacles"][1:] == [
        "scenario",
        "Obstacle avoidance (paper section 5, Figure 1): reach O3 past the obstacles "
        "O1 and O2.",
    ]
