"""The ``pugu`` command on mutated files: never an internal error or a traceback."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from fuzz import harness
from fuzz.strategies import PROBLEM_SEEDS, examples, mutations


@examples(200)
@given(
    seed=st.sampled_from(PROBLEM_SEEDS),
    edits=mutations(most=2),
    command=st.integers(0, len(harness.CLI_COMMANDS) - 1),
)
def test_commands_on_mutated_files_fail_cleanly(
    seed: harness.Seed, edits: list[harness.Mutation], command: int
) -> None:
    text = harness.mutate(seed.text, edits)
    if seed.with_knowledge:
        text = harness.inline(text)
    with tempfile.TemporaryDirectory() as folder:
        harness.cli_target(text, Path(folder), command)
