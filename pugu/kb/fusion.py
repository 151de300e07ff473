"""Rules of one kind fused into one generated function (performance, issue 7).

A simulation cycle calls every concept of the simple strata, every motive
and every process; calling one generated function per rule costs more than
many rules' matching. `pugu.kb.ruletext.fuse` puts their bodies, in order,
into one function with the same arguments and the same effects as calling
each rule's own function in turn:

* `concepts` runs the given concepts (those of the simple strata, which read
  no beliefs), each into its predicate's table, those not chosen skipped
  (their stratum's beliefs are reused), and it returns how many new beliefs
  it added;
* `motives` emits each motive's values through its own appender;
* `processes` adds every process's changes to one set of deltas.

Each is None when some rule has no generated function or the fused source
is too large for the compiler; engines then call the rules one by one. No
rules of a kind fuse into a function that does nothing. `Deferred` holds a
generated function that is compiled only when first asked for.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

from pugu.errors import PugResourceError
from pugu.expr.codegen import constant
from pugu.kb.model import Concept, GeneratedRule, Motive, Process, RuleText
from pugu.kb.rulegen import INDEX_ARGS
from pugu.kb.ruletext import Part, fuse


def concepts(rules: Sequence[Concept]) -> GeneratedRule | None:
    """``_rule(INDEX, _T, _fill, _vt, _maxb) -> new beliefs``.

    Rule ``i`` runs when ``_fill[i]`` is true, into the table
    ``_T[predicate]``.
    """
    return _fused(
        concept_parts(rules), rules, "_T, _fill, _vt, _maxb", "_n", "concepts"
    )


def motives(rules: Sequence[Motive]) -> GeneratedRule | None:
    """``_rule(INDEX, _Es)``: motive ``i`` emits through ``_Es[i]``."""
    return _fused(motive_parts(rules), rules, "_Es", "None", "motives")


def processes(rules: Sequence[Process]) -> GeneratedRule | None:
    """``_rule(INDEX, _D, _Dget)``: every process's changes added to ``_D``."""
    return _fused(process_parts(rules), rules, "_D, _Dget", "None", "processes")


def concept_parts(rules: Sequence[Concept]) -> list[Part] | None:
    """The concepts' texts as `concepts` runs them; None if one has none."""
    parts: list[tuple[tuple[str, ...], RuleText | None]] = []
    for index, rule in enumerate(rules):
        before = (f"if _fill[{index}]:", f"    _F = _T[{constant(rule.name)}]")
        parts.append((before, rule.text))
    return _complete(parts)


def motive_parts(rules: Sequence[Motive]) -> list[Part] | None:
    """The motives' texts as `motives` runs them; None if one has none."""
    return _complete([((f"_emit = _Es[{i}]",), r.text) for i, r in enumerate(rules)])


def process_parts(rules: Sequence[Process]) -> list[Part] | None:
    """The processes' texts as `processes` runs them; None if one has none."""
    return _complete([((), rule.text) for rule in rules])


def _complete(
    parts: Sequence[tuple[tuple[str, ...], RuleText | None]],
) -> list[Part] | None:
    texts = [(before, text) for before, text in parts if text is not None]
    return texts if len(texts) == len(parts) else None


def _fused(
    parts: list[Part] | None,
    rules: Sequence[Concept] | Sequence[Motive] | Sequence[Process],
    extra: str,
    result: str,
    label: str,
) -> GeneratedRule | None:
    if parts is None:
        return None
    if not parts:
        return _no_rules_concepts if result == "_n" else _no_rules
    span = rules[0].rule.span
    try:
        return fuse(parts, f"{INDEX_ARGS}, {extra}", result, label, span)
    except PugResourceError:
        return None


def _no_rules(*_: object) -> None:
    """The fused function of no motives or no processes: nothing to do."""


def _no_rules_concepts(*_: object) -> int:
    """The fused function of no concepts: no new beliefs."""
    return 0


class Deferred:
    """A generated function (or None) made by `make` when first asked for.

    Compiling takes milliseconds that loading knowledge should not pay for
    a function only some uses need (the simulation loop, the fused motives
    and processes of the general path).
    """

    __slots__ = ("_make", "_value")

    def __init__(self, make: Callable[[], GeneratedRule | None]):
        self._make: Callable[[], GeneratedRule | None] | None = make
        self._value: GeneratedRule | None = None

    def get(self) -> GeneratedRule | None:
        """The function, made on the first call."""
        if self._make is not None:
            self._value, self._make = self._make(), None
        return self._value
