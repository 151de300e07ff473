"""The bodies of generated rules: what each kind of rule does with a match.

`pugu.fast.rulegen` writes a rule's matching, binds and tests; the functions
here finish each kind of rule as the reference engines do after
`pugu.match.match_rule` yields an environment, in the same order and with the
same arithmetic:

* a concept (`concept_code`) derives its head belief with the clamped
  veracity and merges it into the inference table (``_F``): new ids, or a
  strictly higher veracity, wins (`pugu.inference`);
* a motive (`motive_text`) appends ``(ids, value)`` for each non-zero value
  (`pugu.utility`);
* a process (`process_text`) adds its changes to the deltas (``_D``) in
  order (`pugu.processing`);
* a skill (`skill_code`), with its parameters bound, returns the mismatch
  and control values of its first match, or None (`pugu.processing`).

Motives and processes only ever run inside the simulation loop, so only
their texts are made. Each returns None when a rule has a shape the
generator does not write (a variable a position needs but no pattern
binds): the checker rejects such rules anyway, and the fast tier declines
knowledge with one.
"""

from __future__ import annotations

from collections.abc import Mapping

from pugu.expr.codegen import constant
from pugu.expr.library import FunctionLibrary
from pugu.fast.kinds import Generated, RuleText
from pugu.fast.rulegen import INDEX_ARGS, RuleSource, belief_lookup
from pugu.kb.model import BeliefPattern, Rule, Slot
from pugu.lang import syntax as syn
from pugu.lang.syntax import Value
from pugu.mind.semantics import (
    ADDED,
    CLAMPED,
    HELD,
    MISMATCH,
    NEGATED,
    REPLACES,
)

RuleForm = syn.ConceptDef | syn.SkillDef | syn.MotiveDef | syn.ProcessDef

_CONCEPT_ARGS = "_F, _vt, _maxb"

Made = tuple[Generated, RuleText]
"""A rule's generated function and its text (for `pugu.fast.ruletext.fuse`)."""


def _matched(
    rule: Rule,
    form: RuleForm,
    library: FunctionLibrary,
    params: Mapping[str, Value],
    on_fail: str,
    bound: Mapping[str, str] | None = None,
    fixed: tuple[str, ...] = (),
    budget: bool = False,
) -> tuple[RuleSource, bool] | None:
    """A writer that has matched `rule` and run its binds and tests.

    The flag is False when the rule can never match (the writer has already
    written the failure); the result is None for a rule left to the
    reference path. `bound` maps variables bound on entry to their locals;
    `fixed` lists the locals the rule is bound to (`RuleSource.define_bound`);
    with `budget` it counts its new beliefs (`RuleSource.open_loop`).
    """
    source = RuleSource(library, params, on_fail, fixed=fixed, budget=budget)
    for name, local in (bound or {}).items():
        source.bind_variable(name, local, text=True)
    if not source.patterns((*rule.elements, *rule.conditions)):
        return source, False
    for name, expr in form.binds:
        if not source.bound(expr):
            return None
        source.binds(((name, expr),))
    if not all(source.bound(t) for t in form.tests):
        return None
    source.tests(form.tests)
    return source, True


def concept_code(
    head: BeliefPattern,
    rule: Rule,
    form: syn.ConceptDef,
    library: FunctionLibrary,
    params: Mapping[str, Value],
    fresh: bool = False,
) -> Made | None:
    """``_rule(INDEX, _F, _vt, _maxb) -> changed``.

    `_F` is the inference table of the head's predicate (ids to belief row),
    `_vt` the inference threshold, `_maxb` the most new beliefs the call may
    add (more asks for the reference path, which reports it). Beliefs are
    made as rows (`pugu.mind.beliefs.BeliefRow`).
    With `fresh` (the predicate's only rule, which derives each key once:
    `pugu.kb.strata.in_key_order`), `_F` starts empty and nothing is compared.
    """
    matched = _matched(rule, form, library, params, "_ch", budget=True)
    if matched is None:
        return None
    source, possible = matched
    source.prologue = (
        "_mismatch = 0.0",
        "_ch = False",
        "_n = 0",
    )
    ids = source.ids(head.ids) if possible else None
    if ids is None:
        return _finish(source, _CONCEPT_ARGS, rule)
    if form.veracity is not None and not source.bound(form.veracity):
        return None
    if form.veracity is None:
        veracity = "1.0"
    else:
        veracity = source.value(form.veracity, number=True)
    clamped = source.fresh("_w")  # min(1.0, max(0.0, v)) of a finite v
    source.emit(f"{clamped} = {CLAMPED.format(veracity=veracity)}")
    for line in _merge_lines(source, head, ids, clamped, fresh):
        source.emit(line)
    return _finish(source, _CONCEPT_ARGS, rule)


def _merge_lines(
    source: RuleSource, head: BeliefPattern, ids: str, veracity: str, fresh: bool
) -> list[str]:
    """Lines that keep the belief if its veracity passes and beats any other.

    A `fresh` table has no belief of this key yet, so nothing is compared.
    """
    items = _head_attrs(head.slots, source)
    made, key = source.fresh("_w"), source.fresh("_w")
    name = constant(head.predicate)
    make = f"{made} = ({name}, {key}, {veracity}{items}); _F[{key}] = {made}"
    start = [f"if {veracity} > _vt:", f"    {key} = {ids}"]
    if fresh:
        return [*start, f"    {make}", "    _n += 1"]
    return [
        *start,
        f"    _old = _dget(_F, {key})",
        "    if _old is None:",
        f"        {make}",
        "        _ch = True",
        "        _n += 1",
        f"    elif {REPLACES.format(new=veracity, old='_bver(_old)')}:",
        f"        {make}",
        "        _ch = True",
    ]


def _head_attrs(slots: tuple[Slot, ...], source: RuleSource) -> str:
    """The head's attributes (sorted by name) as a row's end: ``, 'a', v, ...``."""
    values: dict[str, str] = {}
    for slot in slots:
        if slot.var is None:
            values[slot.attr] = constant(slot.const)
        elif slot.var in source.variables:
            values[slot.attr] = source.variables[slot.var]
    return "".join(f", {constant(n)}, {values[n]}" for n in sorted(values))


def _finish(source: RuleSource, extra: str, rule: Rule) -> Made:
    """Compile `source`; falling off a loop body moves on to the next match."""
    header = f"{INDEX_ARGS}, {extra}" if extra else INDEX_ARGS
    return source.define(header, rule.label, rule.span), source.rule_text()


def motive_text(
    head: BeliefPattern,
    rule: Rule,
    form: syn.MotiveDef,
    library: FunctionLibrary,
    params: Mapping[str, Value],
) -> RuleText | None:
    """The body of ``_rule(INDEX, _emit)``: ``_emit((ids, value))`` if non-zero."""
    matched = _matched(rule, form, library, params, "None")
    if matched is None:
        return None
    source, possible = matched
    ids = source.ids(head.ids) if possible else None
    if ids is None:
        return source.rule_text()
    if not source.bound(form.function):
        return None
    value = source.value(form.function, number=True)
    source.emit(f"if {value} != 0.0: _emit(({ids}, {value}))")
    return source.rule_text()


def _updates(
    source: RuleSource, updates: tuple[syn.Update, ...], by_attribute: bool = False
) -> list[tuple[str, str]] | None:
    """Each update value as ``(entity-attribute key text, local)``, in order.

    The values are computed in the order written; with `by_attribute`, each
    update's items are listed sorted by attribute (stably).
    """
    found: list[tuple[str, str]] = []
    for update in updates:
        term = update.ident
        if isinstance(term, syn.Var):
            local = source.variables.get(term.name)
            if local is None:
                ident = constant("None")  # str(None), as the reference writes it
            else:
                ident = local if term.name in source.texts else f"_str({local})"
        else:
            value = term.value if isinstance(term, syn.Num) else term.name
            ident = constant(str(value))
        items: list[tuple[str, str, str]] = []
        for attr, expr in update.values:
            if not source.bound(expr):
                return None
            local = source.value(expr, number=True)
            key = source.tuple_text([constant(update.kind), ident, constant(attr)])
            items.append((attr, key, local))
        if by_attribute:
            items.sort(key=lambda item: item[0])
        found += [(key, local) for _, key, local in items]
    return found


def process_text(
    rule: Rule,
    form: syn.ProcessDef,
    library: FunctionLibrary,
    params: Mapping[str, Value],
) -> RuleText | None:
    """The body of ``_rule(INDEX, _D, _Dget)``: each change added to the deltas ``_D``.

    The values are computed in the order written; each entity's changes are
    then added in attribute order, so that the deltas' keys often come
    sorted (the order of distinct keys changes no sum).
    """
    matched = _matched(rule, form, library, params, "None")
    if matched is None:
        return None
    source, possible = matched
    if not possible:
        return source.rule_text()
    values = _updates(source, form.changes, by_attribute=True)
    if values is None:
        return None
    for key, local in values:
        name = source.fresh("_w")
        source.emit(f"{name} = {key}")
        total = ADDED.format(old=f"_Dget({name}, 0.0)", value=local)
        source.emit(f"_D[{name}] = {total}")
    return source.rule_text()


def skill_code(
    target: BeliefPattern,
    params_of_skill: tuple[str, ...],
    rule: Rule,
    form: syn.SkillDef,
    library: FunctionLibrary,
    params: Mapping[str, Value],
) -> Generated | None:
    """``_bind(_s0, ...) -> _rule(INDEX)``: ``(mismatch, controls)`` of the first match.

    ``_bind``'s arguments are the skill's parameters, bound to an
    intention's entities (the keys made of them are made then, once);
    ``controls`` is a tuple of ``((type, id, attr), value)`` in the order of
    ``:control``.
    """
    # A repeated parameter is bound to its last argument, as dict(zip()) does.
    locals_ = {name: f"_s{index}" for index, name in enumerate(params_of_skill)}
    fixed = tuple(f"_s{index}" for index in range(len(params_of_skill)))
    matched = _matched(rule, form, library, params, "None", locals_, fixed)
    if matched is None:
        return None
    source, possible = matched
    if not possible:
        return source.define_bound(rule.label, rule.span)
    ids = source.ids(target.ids)
    if ids is None:
        return None
    found, veracity = source.fresh("_q"), source.fresh("_w")
    source.emit(f"{found} = {belief_lookup(constant(target.predicate), ids)}")
    source.emit(f"{veracity} = {HELD.format(row=found)}")
    if target.negated:
        source.emit(f"{veracity} = {NEGATED.format(veracity=veracity)}")
    source.emit(f"_mismatch = {MISMATCH.format(veracity=veracity)}")
    values = _updates(source, form.control)
    if values is None:
        return None
    controls = "(" + "".join(f"({key}, {local}), " for key, local in values) + ")"
    source.emit(f"return (_mismatch, {controls})")
    return source.define_bound(rule.label, rule.span)
