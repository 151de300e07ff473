"""The reader (and the printer) on random and mutated text: forms or a `PugError`."""

from __future__ import annotations

import tempfile
from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from fuzz import harness
from fuzz.strategies import SEEDS, SEXPR_TEXT, examples, mutations
from pugu.errors import PugError
from pugu.lang.printer import format_file
from pugu.lang.reader import read, read_file
from pugu.lang.span import Source


@examples(1300)
@given(text=SEXPR_TEXT)
def test_random_text_is_read_or_rejected(text: str) -> None:
    try:
        harness.read_target(text)
    except PugError as error:
        error.render()


@examples(500)
@given(seed=st.sampled_from(SEEDS), edits=mutations())
def test_mutated_files_are_read_or_rejected(
    seed: harness.Seed, edits: list[harness.Mutation]
) -> None:
    try:
        harness.read_target(harness.mutate(seed.text, edits))
    except PugError as error:
        error.render()


@examples(200)
@given(data=st.binary(max_size=200))
def test_random_bytes_in_a_file_are_read_or_rejected(data: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "random.pug"
        path.write_bytes(data)
        try:
            read_file(path)
        except PugError as error:
            error.render()


@examples(300)
@given(seed=st.sampled_from(SEEDS), edits=mutations(harness.GENTLE_OPS))
def test_formatting_a_mutated_file_keeps_its_structure(
    seed: harness.Seed, edits: list[harness.Mutation]
) -> None:
    try:
        sfile = read(Source("<fuzz>", harness.mutate(seed.text, edits)))
    except PugError:
        return
    text = format_file(sfile)
    again = read(Source("<formatted>", text))
    assert again.forms == sfile.forms
    assert format_file(again) == text
