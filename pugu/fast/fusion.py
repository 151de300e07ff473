"""Rules of one kind fused into one generated function (performance, issue 7).

Inference calls every concept of the simple strata; calling one generated
function per rule costs more than many rules' matching.
`pugu.fast.ruletext.fuse` puts their bodies, in order, into one function
with the same arguments and the same effects as calling each rule's own
function in turn: `concepts` runs the given concepts (those of the simple
strata, which read no beliefs), each into its predicate's table, those not
chosen skipped (their stratum's beliefs are reused), and it returns how
many new beliefs it added. It is None when some rule has no generated text
or the fused source is too large for the compiler.

The simulation loop (`pugu.fast.loop`) inlines the motives' and the
processes' bodies the same way (`motive_parts`, `process_parts`).
"""

from __future__ import annotations

from collections.abc import Sequence

from pugu.errors import PugResourceError
from pugu.expr.codegen import constant
from pugu.fast.kinds import FusedConcepts, RuleText
from pugu.fast.rulegen import INDEX_ARGS
from pugu.fast.ruletext import Part, fuse
from pugu.lang.span import Span


def concepts(
    names: Sequence[str], texts: Sequence[RuleText | None], span: Span | None
) -> FusedConcepts | None:
    """``_rule(INDEX, _T, _fill, _vt, _maxb) -> new beliefs``.

    Rule ``i`` (of predicate ``names[i]``) runs when ``_fill[i]`` is true,
    into the table ``_T[predicate]``.
    """
    parts = concept_parts(names, texts)
    if parts is None:
        return None
    if not parts or span is None:
        return _no_rules
    try:
        fused: FusedConcepts = fuse(
            parts, f"{INDEX_ARGS}, _T, _fill, _vt, _maxb", "_n", "concepts", span
        )
    except PugResourceError:
        return None
    return fused


def concept_parts(
    names: Sequence[str], texts: Sequence[RuleText | None]
) -> list[Part] | None:
    """The concepts' texts as `concepts` runs them; None if one has none."""
    parts: list[tuple[tuple[str, ...], RuleText | None]] = []
    for index, (name, text) in enumerate(zip(names, texts, strict=True)):
        before = (f"if _fill[{index}]:", f"    _F = _T[{constant(name)}]")
        parts.append((before, text))
    return _complete(parts)


def motive_parts(texts: Sequence[RuleText | None]) -> list[Part] | None:
    """The motives' texts as the loop runs them; None if one has none."""
    return _complete([((f"_emit = _Es[{i}]",), t) for i, t in enumerate(texts)])


def process_parts(texts: Sequence[RuleText | None]) -> list[Part] | None:
    """The processes' texts as the loop runs them; None if one has none."""
    return _complete([((), text) for text in texts])


def _complete(
    parts: Sequence[tuple[tuple[str, ...], RuleText | None]],
) -> list[Part] | None:
    texts = [(before, text) for before, text in parts if text is not None]
    return texts if len(texts) == len(parts) else None


def _no_rules(*_: object, **__: object) -> int:
    """The fused function of no concepts: no new beliefs."""
    return 0
