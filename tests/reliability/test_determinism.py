"""Same input, same bytes: across runs and across hash seeds.

Each hash seed runs, in a fresh interpreter, ``plan``, ``simulate``,
``infer`` and ``check`` with ``--json`` (plan and simulate also with a
trace). Outputs and traces must be byte-identical once measured times are
taken out, and those live only in fields named for them (``seconds``, or a
name ending in ``_seconds``). A run stopped by ``cpu-limit`` is the one
documented exception (docs/reliability.md) and is not run here.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

SEEDS = ("0", "1", "4242")

DRIVER = """
import contextlib, io, json, sys
from pugu.cli import main
results = {}
for name, args in json.loads(sys.argv[1]).items():
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(args)
    results[name] = [code, out.getvalue()]
print(json.dumps(results))
"""


def _commands(folder: Path) -> dict[str, list[str]]:
    bad = Path(__file__).parent.parent / "lang" / "data" / "bad" / "several-errors.pug"
    return {
        "plan": [
            "plan",
            "rover/selection",
            "--json",
            "--trace",
            str(folder / "plan.jsonl"),
        ],
        "simulate": [
            "simulate",
            "rover/obstacles",
            "--intention",
            "(move-to R1 O3)",
            "--intention",
            "(avoid-on-left R1 O1)",
            "--json",
            "--trace",
            str(folder / "simulate.jsonl"),
        ],
        "infer": ["infer", "rover/delivery", "--json"],
        "check": ["check", "rover/rover", "rover/obstacles", str(bad), "--json"],
    }


def _timeless(value: Any) -> Any:
    """`value` without the fields that hold measured times."""
    if isinstance(value, dict):
        return {
            k: _timeless(v)
            for k, v in value.items()
            if k != "seconds" and not k.endswith("_seconds")
        }
    if isinstance(value, list):
        return [_timeless(v) for v in value]
    return value


def _run(seed: str, folder: Path) -> dict[str, Any]:
    folder.mkdir()
    env = {**os.environ, "PYTHONHASHSEED": seed}
    done = subprocess.run(
        [sys.executable, "-c", DRIVER, json.dumps(_commands(folder))],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    results = json.loads(done.stdout)
    outputs: dict[str, Any] = {}
    for name, (code, text) in results.items():
        data = _timeless(json.loads(text))
        outputs[name] = (code, json.dumps(data, sort_keys=True))
        if "seconds" not in text:
            outputs[name] = (code, text)  # no measured time: the bytes as printed
    for trace in sorted(folder.glob("*.jsonl")):
        text = trace.read_text(encoding="utf-8")
        lines = [json.dumps(_timeless(json.loads(x))) for x in text.splitlines()]
        outputs[trace.name] = lines if "seconds" in text else text
    return outputs


def test_outputs_and_traces_do_not_depend_on_the_hash_seed(tmp_path: Path) -> None:
    runs = [_run(seed, tmp_path / f"seed-{seed}") for seed in SEEDS]
    assert set(runs[0]) == {
        "plan",
        "simulate",
        "infer",
        "check",
        "plan.jsonl",
        "simulate.jsonl",
    }
    assert runs[0]["check"][0] == 1  # the bad file's diagnostics are in the output
    for name in runs[0]:
        assert runs[0][name] == runs[1][name] == runs[2][name], name
