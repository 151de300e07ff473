"""Checks of what one rule's form says, found before anything runs.

* W214 ``target-variable``: a skill's ``:target`` id that is a variable but
  not one of the skill's parameters (an intention binds only the
  parameters, so the target of its motion plan cannot be known, and
  planning or simulating with it stops with an error);
* E121 ``symbol-value``: a motive's ``:function`` or a concept's
  ``:veracity`` written as a bare symbol, which is no number (the paper's
  language has no symbol-valued utility or veracity);
* W213 ``id-count-differs``, in `check_concept_ids`: the rules of one
  concept relate different numbers of ids, so each pattern naming it
  matches the beliefs of some of its rules only.

Entry points: `check_forms`, `check_concept_ids`.
"""

from __future__ import annotations

from pugu.kb.check_index import Index, error, name_span, warning
from pugu.kb.diagnostics import Diagnostic
from pugu.lang.syntax import ConceptDef, MotiveDef, SkillDef, Sym, Var


def check_forms(index: Index) -> list[Diagnostic]:
    """W214 and E121 for every rule of `index`."""
    out: list[Diagnostic] = []
    for label, rule in index.rules():
        if isinstance(rule, SkillDef):
            out.extend(_target_variables(label, rule))
        if isinstance(rule, MotiveDef) and isinstance(rule.function, Sym):
            out.append(_symbol_value(label, ":function", rule.function))
        if isinstance(rule, ConceptDef) and isinstance(rule.veracity, Sym):
            out.append(_symbol_value(label, ":veracity", rule.veracity))
    return out


def _target_variables(label: str, skill: SkillDef) -> list[Diagnostic]:
    """W214 for each target variable some pattern binds but no parameter names.

    A variable nothing binds is E101's (`pugu.kb.check_scope`).
    """
    params = {p.name for p in skill.params}
    bound = {name for name, _ in skill.binds}
    for pattern in (*skill.elements, *skill.conditions):
        terms = (*pattern.ids, *(term for _, term in pattern.attrs))
        bound.update(t.name for t in terms if isinstance(t, Var))
    shown = " ".join(f"?{p.name}" for p in skill.params) or "no parameters"
    return [
        warning(
            "W214",
            f"?{term.name} in the :target of {label} is not a parameter of the "
            f"skill: expected target ids among its parameters ({shown})",
            term.span,
        )
        for term in skill.target.ids
        if isinstance(term, Var) and term.name in bound - params
    ]


def _symbol_value(label: str, field: str, value: Sym) -> Diagnostic:
    return error(
        "E121",
        f"{field} of {label} is the symbol {value.name}, not a number: expected "
        "a number or an expression that gives one",
        value.span,
    )


def check_concept_ids(index: Index) -> list[Diagnostic]:
    """W213 at each rule of a concept relating another number of ids than its first."""
    out: list[Diagnostic] = []
    for name, rules in index.concepts.items():
        first = rules[0]
        count = len(first.head.ids)
        for rule in rules[1:]:
            found = len(rule.head.ids)
            if found == count:
                continue
            out.append(
                warning(
                    "W213",
                    f"concept {name} relates {found} {_ids(found)} here but "
                    f"{count} {_ids(count)} at {first.head.span.location()}: "
                    f"expected every rule of {name} to relate {count} {_ids(count)}",
                    name_span(rule.head.span, name),
                )
            )
    return out


def _ids(count: int) -> str:
    return "id" if count == 1 else "ids"
