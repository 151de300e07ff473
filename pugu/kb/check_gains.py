"""Checks of a skill's PID gains: each stands beside a proportional control.

A skill's ``:integral`` and ``:derivative`` clauses give gains for entity
attributes that its ``:control`` sets (docs/language.md, "PID control"). A
gain for an attribute the skill does not control, or a second gain for one
attribute in one field, is error E119. Expressions in gains are checked
with every other expression (`pugu.kb.check_scope`: ``$MISMATCH`` is not
allowed in a gain, E109).
"""

from __future__ import annotations

from collections.abc import Iterator

from pugu.kb.check_index import Index, error
from pugu.kb.diagnostics import Diagnostic
from pugu.lang.syntax import Num, SkillDef, Sym, Term, Update, Var

Slot = tuple[str, str, str]
"""A controlled attribute as written: ``(type, id text, attribute)``."""


def check_gains(index: Index) -> list[Diagnostic]:
    """E119 for every gain that no proportional control stands beside."""
    out: list[Diagnostic] = []
    for label, rule in index.rules():
        if isinstance(rule, SkillDef) and (rule.integral or rule.derivative):
            out.extend(_skill_gains(label, rule))
    return out


def _skill_gains(label: str, skill: SkillDef) -> Iterator[Diagnostic]:
    controlled = {slot for update in skill.control for slot, _ in _slots(update)}
    for field, gains in (
        (":integral", skill.integral),
        (":derivative", skill.derivative),
    ):
        seen: set[Slot] = set()
        for update in gains:
            for slot, text in _slots(update):
                if slot in seen:
                    yield error(
                        "E119",
                        f"second {field} gain for {text} in {label}: expected one "
                        "gain per controlled attribute",
                        update.span,
                    )
                elif slot not in controlled:
                    yield error(
                        "E119",
                        f"{field} gain for {text} in {label}, which its :control "
                        "does not set: expected a gain beside a proportional "
                        "control of the same attribute",
                        update.span,
                    )
                seen.add(slot)


def _slots(update: Update) -> Iterator[tuple[Slot, str]]:
    ident = _term_text(update.ident)
    for attr, _ in update.values:
        yield (update.kind, ident, attr), f"^{attr} of ({update.kind} ^id {ident})"


def _term_text(term: Term) -> str:
    match term:
        case Var(name=name):
            return f"?{name}"
        case Sym(name=name):
            return name
        case Num(value=value):
            return repr(value)
