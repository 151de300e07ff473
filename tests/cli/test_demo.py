"""``pugu demo``: the four paper scenarios, their Table 3 texts and pictures."""

from __future__ import annotations

import json
import os
from contextlib import redirect_stdout
from io import StringIO
from pathlib import Path
from typing import Any

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

from PIL import Image  # noqa: E402

from pugu.cli import main  # noqa: E402

SIGNATURES = {".png": b"\x89PNG\r\n\x1a\n", ".gif": b"GIF89a"}


@pytest.fixture(scope="module")
def demo(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """One run of ``pugu demo --json`` into a fresh folder (it is the slow part)."""
    out = tmp_path_factory.mktemp("demo") / "pictures"  # made by the demo
    stdout = StringIO()
    with redirect_stdout(stdout):
        assert main(["demo", "--out", str(out), "--json"]) == 0
    return out, json.loads(stdout.getvalue())


def test_demo_plans_the_four_scenarios_as_the_paper(
    demo: tuple[Path, dict[str, Any]],
) -> None:
    _, data = demo
    summary = {
        s["scenario"]: (s["status"], [p["steps"] for p in s["plans"]])
        for s in data["scenarios"]
    }
    assert summary == {
        "navigation": ("solved", [98]),
        "obstacles": ("solved", [86]),
        "delivery": ("solved", [100]),
        "selection": ("solved", [153, 239]),
    }
    obstacles = data["scenarios"][1]["plans"][0]["motion_plans"]
    assert obstacles == ["(move-to R1 O3)(avoid-on-left R1 O1)(avoid-on-right R1 O2)"]


def test_demo_writes_every_picture_as_a_valid_image(
    demo: tuple[Path, dict[str, Any]],
) -> None:
    out, data = demo
    written = {Path(f["path"]).name: f["kind"] for f in data["files"]}
    for name in ("navigation", "obstacles", "delivery", "selection"):
        assert written[f"{name}.txt"] == "table"
        assert written[f"{name}.png"] == "trajectory"
        assert written[f"{name}-series.png"] == "series"
    assert written["obstacles-compare.png"] == "compare"  # Figure 1a against 1b
    assert written["obstacles.gif"] == "animation"
    assert sorted(p.name for p in out.iterdir()) == sorted(written)  # no leftovers
    for name in written:
        path = out / name
        signature = SIGNATURES.get(path.suffix)
        if signature is None:
            continue
        assert path.read_bytes()[: len(signature)] == signature
        with Image.open(path) as image:
            image.load()
            assert image.width > 200 and image.height > 150
    with Image.open(out / "obstacles.gif") as gif:
        frames = next(f["frames"] for f in data["files"] if f["kind"] == "animation")
        assert getattr(gif, "n_frames", 1) == frames > 10


def test_demo_tables_are_the_plan_commands_table_3(
    demo: tuple[Path, dict[str, Any]], capsys: pytest.CaptureFixture[str]
) -> None:
    out, _ = demo
    assert main(["plan", "rover/navigation"]) == 0
    rendered = capsys.readouterr().out
    table = (out / "navigation.txt").read_text(encoding="utf-8")
    body = table.split("\n", 1)[1]  # the header line words the counts itself
    assert body.strip() in rendered
    assert "Mplan:   ((turn-to-oblique R1 O1))" in body


def test_demo_text_prints_tables_and_one_summary_per_scenario(
    capsys: pytest.CaptureFixture[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr("pugu.cli.demo._draw", lambda item, out: [])
    assert main(["demo", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.count("Mplan:") == 2 + 1 + 3 + 12  # motion plans of every plan
    summaries = [line for line in out.splitlines() if " s" in line and "best:" in line]
    assert [line.split(":")[0] for line in summaries] == [
        "navigation",
        "obstacles",
        "delivery",
        "selection",
    ]
    assert "selection: solved, 2 plans; best: 6 motion plans, 153 states" in out
    assert "\x1b[" not in out  # piped: no spinner, no colour


def test_demo_refuses_an_out_folder_it_cannot_make(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    blocker = tmp_path / "taken"
    blocker.write_text("x", encoding="utf-8")
    assert main(["demo", "--out", str(blocker)]) == 2
    assert "is a file" in capsys.readouterr().err
    assert main(["demo", "--out", str(blocker / "inside")]) == 2
    assert f"cannot write to {blocker / 'inside'}" in capsys.readouterr().err
