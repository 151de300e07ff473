"""Hypothesis strategies for the fuzz tests, and how many examples each runs.

The default run keeps inputs small and tries a little over 5,000 of them in
all. ``PUGU_FUZZ_SCALE=N`` multiplies every test's count by N: the long
profile of docs/reliability.md (``PUGU_FUZZ_SCALE=200`` tries about a
million).
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings
from hypothesis import strategies as st

from fuzz import harness

SCALE = max(1, int(os.environ.get("PUGU_FUZZ_SCALE", "1")))

SEEDS = harness.seeds()
PROBLEM_SEEDS = [s for s in SEEDS if "(scenario" in s.text]
SMALL_SEEDS = [s for s in SEEDS if len(s.text) < 2000]


def examples(count: int) -> settings:
    """Settings for a fuzz test of `count` examples (times the scale)."""
    return settings(
        max_examples=count * SCALE,
        deadline=None,
        suppress_health_check=[
            HealthCheck.too_slow,
            HealthCheck.data_too_large,
            HealthCheck.filter_too_much,
        ],
    )


LONG_ATOMS = st.builds(
    lambda head, n: head + "a" * n,
    st.sampled_from(("a", "?a", "^a", ":a", "$a", "1")),
    st.sampled_from((70, 300, 5000, 100_000)),
)

PAYLOADS = st.one_of(
    st.sampled_from(harness.HUGE + harness.NONFINITE + harness.WEIRD),
    st.sampled_from(harness.ATOMS),
    st.text(min_size=1, max_size=6),
    LONG_ATOMS,
)


def mutations(
    ops: tuple[str, ...] = harness.OPS,
    most: int = 4,
    payloads: st.SearchStrategy[str] = PAYLOADS,
) -> st.SearchStrategy[list[harness.Mutation]]:
    """Lists of one to `most` mutations drawn from `ops`, with `payloads`."""
    mutation = st.builds(
        harness.Mutation,
        op=st.sampled_from(ops),
        at=st.integers(0, 1 << 16),
        other=st.integers(0, 1 << 16),
        payload=payloads,
    )
    return st.lists(mutation, min_size=1, max_size=most)


SEXPR_TEXT = st.text(
    alphabet=st.one_of(
        st.sampled_from(list('()?^:$;"\n \t.-+eE0123456789abcxyz*/<=>')),
        st.characters(),
    ),
    max_size=120,
)
"""Short random texts, mostly of the characters the language uses."""
