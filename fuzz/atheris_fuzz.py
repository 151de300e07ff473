"""Coverage-guided fuzzing of pugu with atheris (the optional ``fuzz`` extra).

Usage (from the repository root, after ``pip install -e '.[fuzz]'``)::

    .venv/bin/python fuzz/atheris_fuzz.py -atheris_runs=1000000
    PUGU_FUZZ_TARGET=engine .venv/bin/python fuzz/atheris_fuzz.py -max_total_time=3600

libFuzzer options (``-atheris_runs``, ``-max_total_time``, a corpus folder)
pass through. Each input's first byte chooses what it is: raw text for the
reader, or a shipped rover seed (`fuzz.harness`) with mutations decoded from
the rest of the bytes. The target (``PUGU_FUZZ_TARGET``: ``check``, the
default, ``read``, ``engine`` or ``paths``) runs and may raise only a
`PugError`; any other exception (for ``paths``, a difference between the
generated simulation loop and the general path) is a crash, which atheris
reports with the input that caused it.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import atheris

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))

with atheris.instrument_imports():
    from fuzz import harness
    from pugu.errors import PugError

SEEDS = harness.seeds()
TARGET = os.environ.get("PUGU_FUZZ_TARGET", "check")
PAYLOADS = harness.HUGE + harness.NONFINITE + harness.WEIRD + harness.ATOMS


def _mutations(data: atheris.FuzzedDataProvider) -> list[harness.Mutation]:
    found = []
    for _ in range(data.ConsumeIntInRange(1, 4)):
        op = harness.OPS[data.ConsumeIntInRange(0, len(harness.OPS) - 1)]
        at = data.ConsumeIntInRange(0, 1 << 16)
        other = data.ConsumeIntInRange(0, 1 << 16)
        if data.ConsumeBool():
            payload = PAYLOADS[data.ConsumeIntInRange(0, len(PAYLOADS) - 1)]
        else:
            payload = data.ConsumeUnicodeNoSurrogates(8) or "x"
        found.append(harness.Mutation(op, at, other, payload))
    return found


def test_one_input(raw: bytes) -> None:
    """Run one input; only a `PugError` may come out."""
    data = atheris.FuzzedDataProvider(raw)
    if data.ConsumeIntInRange(0, 3) == 0:
        seed = harness.Seed("raw", data.ConsumeUnicodeNoSurrogates(4096), False)
        text = seed.text
    else:
        seed = SEEDS[data.ConsumeIntInRange(0, len(SEEDS) - 1)]
        text = harness.mutate(seed.text, _mutations(data))
    try:
        if TARGET == "read":
            harness.read_target(text)
        elif TARGET == "engine":
            harness.engine_target(text, seed.with_knowledge)
        elif TARGET == "paths":
            harness.paths_target(text, seed.with_knowledge)
        else:
            harness.check_target(text, seed.with_knowledge)
    except PugError:
        pass


def main() -> None:
    """Hand the fuzzer to atheris; it runs until its options say stop."""
    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()


if __name__ == "__main__":
    main()
