"""Near misses: the known name a misspelt one most likely meant.

Every "did you mean" of pugu comes from `suggest`: the checker's (concepts,
functions, keywords), the command line's (scenario and setting names, the
entities of an intention). Comparing a name with every candidate costs time
in proportion to their number; with more than `MAX_SUGGESTION_CANDIDATES`
candidates nothing is suggested, so a file with many thousands of names and
errors is still checked in linear time.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable

MAX_SUGGESTION_CANDIDATES = 300
"""The most candidates a near miss is looked for among."""


CUTOFF = 0.6
"""How alike (0 to 1, `difflib`'s ratio) a candidate must be to be suggested."""


def closest(name: str, candidates: Iterable[str], cutoff: float = CUTOFF) -> str | None:
    """The candidate closest to `name`, if one is at least `cutoff` alike."""
    pool = set(itertools.islice(candidates, 4 * MAX_SUGGESTION_CANDIDATES + 1))
    if len(pool) > MAX_SUGGESTION_CANDIDATES:
        return None
    import difflib  # only a name that is not known asks (start-up, issue 17)

    close = difflib.get_close_matches(name, sorted(pool), n=1, cutoff=cutoff)
    return close[0] if close else None


def suggest(name: str, candidates: Iterable[str], cutoff: float = CUTOFF) -> str:
    """`` (did you mean X?)`` for a close candidate, else the empty string."""
    found = closest(name, candidates, cutoff)
    return f" (did you mean {found}?)" if found is not None else ""


def suggest_all(name: str, candidates: Iterable[str], cutoff: float = CUTOFF) -> str:
    """`suggest`, naming every candidate as close as the closest.

    `` (did you mean O1, O2 or O3?)`` when several are equally alike: short
    names such as entity ids often are. At most five are named.
    """
    pool = sorted(set(itertools.islice(candidates, MAX_SUGGESTION_CANDIDATES + 1)))
    if len(pool) > MAX_SUGGESTION_CANDIDATES:
        return ""
    import difflib  # only a name that is not known asks (start-up, issue 17)

    scored = []
    for candidate in pool:
        matcher = difflib.SequenceMatcher(None, name, candidate)
        if matcher.ratio() >= cutoff:
            scored.append((matcher.ratio(), candidate))
    if not scored:
        return ""
    best = max(score for score, _ in scored)
    tied = [c for score, c in scored if score == best][:5]
    listed = tied[0] if len(tied) == 1 else f"{', '.join(tied[:-1])} or {tied[-1]}"
    return f" (did you mean {listed}?)"
