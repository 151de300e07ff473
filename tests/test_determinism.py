"""Same input, same bytes: across runs and across hash seeds."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path


def _plan(seed: str, trace: Path) -> tuple[str, bytes]:
    env = {**os.environ, "PYTHONHASHSEED": seed}
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pugu",
            "plan",
            "rover/selection",
            "--json",
            "--trace",
            str(trace),
        ],
        capture_output=True,
        text=True,
        env=env,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    data = json.loads(done.stdout)
    data["stats"].pop("seconds")
    return json.dumps(data, sort_keys=True), trace.read_bytes()


def test_plan_output_and_trace_do_not_depend_on_the_hash_seed(tmp_path: Path) -> None:
    runs = [_plan(seed, tmp_path / f"{seed}.jsonl") for seed in ("0", "1", "4242")]
    assert runs[0] == runs[1] == runs[2]
