"""Which rules a loop over wide types runs on columns, and with what names.

`Wide` describes one set of wide types for `pugu.fast.loop.simulation_loop`:
the types, the column texts of every rule (`pugu.fast.columnrules`), the
predicates whose beliefs come from columns, and the names the column code
calls (`pugu.fast.columns.NAMES`, given by `pugu.fast.compiled`, which
alone imports numpy's module). A rule runs on columns when one of its
patterns ranges over a wide type; such a rule without a column text makes
the loop over these types impossible (`chosen` gives None texts then).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from pugu.fast.kinds import RuleText, Texts
from pugu.kb.model import EntityPattern, Motive, Process, Rule
from pugu.kb.strata import Stratum
from pugu.records import record


@record
class Wide:
    """A set of wide types, the rules' column texts and the column code's names."""

    kinds: frozenset[str]
    columns: Texts
    names: Mapping[str, object]
    predicates: Mapping[str, str]  # a concept's predicate over a wide type: the type

    def chosen(
        self,
        texts: Texts,
        strata: Sequence[Stratum],
        motives: Sequence[Motive],
        processes: Sequence[Process],
    ) -> Texts:
        """Each rule's text: its column text where it ranges over a wide type."""
        concepts = list(texts.concepts)
        for stratum in strata:
            for concept in stratum.concepts:
                if over(concept.rule, self.kinds) is not None:
                    order = concept.rule.order
                    concepts[order] = self.columns.concepts[order]
        return Texts(
            concepts,
            self._picked(
                [m.rule for m in motives], texts.motives, self.columns.motives
            ),
            self._picked(
                [p.rule for p in processes], texts.processes, self.columns.processes
            ),
        )

    def _picked(
        self,
        rules: Sequence[Rule],
        scalar: Sequence[RuleText | None],
        columns: Sequence[RuleText | None],
    ) -> list[RuleText | None]:
        """`scalar`, with the column text of each rule over a wide type instead."""
        picked = list(scalar)
        for rule in rules:
            if over(rule, self.kinds) is not None:
                picked[rule.order] = columns[rule.order]
        return picked


def over(rule: Rule, kinds: frozenset[str]) -> str | None:
    """The wide type one of `rule`'s patterns ranges over, if any."""
    for pattern in (*rule.elements, *rule.conditions):
        if isinstance(pattern, EntityPattern) and pattern.kind in kinds:
            return pattern.kind
    return None


def columns_local(kind: str) -> str:
    """The loop's local holding a wide type's `Columns` in the current state."""
    return f"_C{kind.encode().hex()}"


def changes_local(kind: str) -> str:
    """The loop's local holding a wide type's `Changes` in the current cycle."""
    return f"_CD{kind.encode().hex()}"
