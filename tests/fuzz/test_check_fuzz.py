"""Reader, builder and checker on mutated rover files: diagnostics or a `PugError`."""

from __future__ import annotations

from hypothesis import given
from hypothesis import strategies as st

from fuzz import harness
from fuzz.strategies import SEEDS, SMALL_SEEDS, examples, mutations
from pugu.errors import PugError


def _check(seed: harness.Seed, edits: list[harness.Mutation]) -> None:
    try:
        harness.check_target(harness.mutate(seed.text, edits), seed.with_knowledge)
    except PugError as error:
        error.render()


@examples(800)
@given(seed=st.sampled_from(SMALL_SEEDS), edits=mutations(harness.GENTLE_OPS))
def test_balanced_mutations_of_rules_are_checked(
    seed: harness.Seed, edits: list[harness.Mutation]
) -> None:
    _check(seed, edits)


@examples(500)
@given(seed=st.sampled_from(SMALL_SEEDS), edits=mutations())
def test_any_mutation_of_rules_is_checked(
    seed: harness.Seed, edits: list[harness.Mutation]
) -> None:
    _check(seed, edits)


@examples(200)
@given(seed=st.sampled_from(SEEDS), edits=mutations(most=2))
def test_mutated_whole_files_are_checked(
    seed: harness.Seed, edits: list[harness.Mutation]
) -> None:
    _check(seed, edits)
