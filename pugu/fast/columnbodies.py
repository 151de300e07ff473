"""The bodies of rules over columns: what each kind does with its entities at once.

`pugu.fast.columnrules.ColumnSource` matches a rule whose last pattern
ranges over a wide type, with its binds and tests; the functions here
finish each kind of rule as `pugu.fast.rulebody`'s do with each match, in
the same order:

* a concept (only a predicate's sole rule, `fresh`) adds one run of
  beliefs to its `pugu.fast.columns.BeliefColumns` (``_F``);
* a motive emits ``(ids, value)`` for each matching entity whose value is
  not zero, in row order;
* a process adds its changes to the type's `pugu.fast.columns.Changes`
  (``_CD`` and the type's name in hexadecimal).

Each returns None for a rule the column writers do not take (another
shape, an expression `pugu.fast.columnexpr` does not write): the loop over
that type is then not made.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from functools import partial

from pugu.expr.codegen import constant
from pugu.expr.library import FunctionLibrary
from pugu.fast.columnexpr import NotColumnar
from pugu.fast.columnrules import ColumnSource
from pugu.fast.kinds import RuleText
from pugu.fast.rulebody import RuleForm
from pugu.fast.wide import changes_local
from pugu.kb.model import BeliefPattern, Rule, Slot
from pugu.lang import syntax as syn
from pugu.lang.syntax import Value, Var
from pugu.mind.semantics import CLAMPED_COLUMN
from pugu.records import record


@record
class Writing:
    """What every column rule is written with: functions, parameters, wide types."""

    library: FunctionLibrary
    params: Mapping[str, Value]
    wide: frozenset[str]


def _matched(
    rule: Rule, form: RuleForm, writing: Writing, budget: bool = False
) -> ColumnSource:
    """A column writer that has matched `rule` and run its binds and tests."""
    source = ColumnSource(
        writing.library, writing.params, "None", budget=budget, wide=writing.wide
    )
    if not source.patterns((*rule.elements, *rule.conditions)) or source.kind is None:
        raise NotColumnar("no wide pattern")
    for name, expr in form.binds:
        if not source.bound(expr):
            raise NotColumnar("an unbound variable")
        source.binds(((name, expr),))
    if not all(source.bound(t) for t in form.tests):
        raise NotColumnar("an unbound variable")
    source.tests(form.tests)
    return source


def _written(build: Callable[[], ColumnSource]) -> RuleText | None:
    """The text `build` writes, or None for a rule the column writers do not take."""
    try:
        return build().rule_text()
    except NotColumnar:
        return None


def concept_columns(
    head: BeliefPattern, rule: Rule, form: syn.ConceptDef, writing: Writing
) -> RuleText | None:
    """The body of a predicate's sole rule over columns: ``_F.add(run)``, ``_n``."""
    return _written(partial(_concept, head, rule, form, writing))


def _concept(
    head: BeliefPattern, rule: Rule, form: syn.ConceptDef, writing: Writing
) -> ColumnSource:
    source = _matched(rule, form, writing, budget=True)
    source.prologue = ("_mismatch = 0.0", "_ch = False", "_n = 0")
    before = source.split_ids(head.ids)
    veracity = "1.0"
    if form.veracity is not None:
        veracity = source.value(form.veracity, number=True)
    clamped = source.fresh("_w")
    source.emit(f"{clamped} = {CLAMPED_COLUMN.format(veracity=veracity)}")
    attrs = _head_columns(head.slots, source)
    source.emit(
        f"_n += _F.add({before}, {source.mask} & ({clamped} > _vt), {clamped}, {attrs})"
    )
    source.emit("if _n > _maxb: _replay()")
    return source


def _head_columns(slots: tuple[Slot, ...], source: ColumnSource) -> str:
    """The head's attributes (sorted by name) as ``(('a', values), ...)`` text."""
    values: dict[str, str] = {}
    for slot in slots:
        if slot.var is None:
            values[slot.attr] = constant(slot.const)
        elif slot.var in source.variables:
            if slot.var == source.ident:
                raise NotColumnar("an id as a head attribute")
            values[slot.attr] = source.variables[slot.var]
    items = "".join(f"({constant(n)}, {values[n]}), " for n in sorted(values))
    return f"({items})"


def motive_columns(
    head: BeliefPattern, rule: Rule, form: syn.MotiveDef, writing: Writing
) -> RuleText | None:
    """The body of a motive over columns: ``_emit((ids, value))`` where non-zero."""
    return _written(partial(_motive, head, rule, form, writing))


def _motive(
    head: BeliefPattern, rule: Rule, form: syn.MotiveDef, writing: Writing
) -> ColumnSource:
    source = _matched(rule, form, writing)
    before = source.split_ids(head.ids)
    value = source.value(form.function, number=True)
    ids = source.variables[source.ident or ""]
    source.emit(f"for _ci, _cx in _emits({ids}, {source.mask}, {value}):")
    source.emit(f"    _emit(((*{before}, _ci), _cx))")
    return source


def process_columns(
    rule: Rule, form: syn.ProcessDef, writing: Writing
) -> RuleText | None:
    """The body of a process over columns: its changes added to the type's totals."""
    return _written(partial(_process, rule, form, writing))


def _process(rule: Rule, form: syn.ProcessDef, writing: Writing) -> ColumnSource:
    source = _matched(rule, form, writing)
    kind = source.kind or ""
    made: list[tuple[str, str]] = []
    for update in form.changes:
        term = update.ident
        if update.kind != kind or not isinstance(term, Var):
            raise NotColumnar("a change to another entity")
        if term.name != source.ident:
            raise NotColumnar("a change to another entity")
        for attr, expr in update.values:
            made.append((attr, source.value(expr, number=True)))
    for attr, local in sorted(made, key=lambda item: item[0]):
        source.emit(
            f"{changes_local(kind)}.add({constant(attr)}, {source.mask}, {local})"
        )
    return source
