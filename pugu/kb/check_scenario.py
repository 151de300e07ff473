"""Checks that need a problem file: settings, percepts, controls, reachability.

A knowledge file is a library that many scenarios share, so what a
particular scenario lacks is never held against the knowledge file in
general: a rule over a type with no percept in this scenario simply does not
apply here. What *is* reported, and only when a scenario is checked:

- a setting that is neither a known setting nor a declared parameter, or a
  value out of its range (errors);
- two percepts with one ``^id`` (error);
- a skill's ``:control`` setting an attribute the scenario's ``:controls``
  do not declare (warning);
- a pattern requiring an attribute that no percept of its type has, no
  control declares and no process or skill writes, when the scenario has
  percepts of that type (warning: the rule can never match);
- an ``:elements`` type that no percept or control has and no other rule
  mentions, which is most likely a misspelling (warning);
- a goal naming an entity no percept has (warning);
- a ``:noise`` or ``:tolerances`` entry naming a type or an attribute that no
  percept, control or update gives (error E120);
- a concept defined in the problem file itself that no condition, target,
  goal or motive uses (warning).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable

from pugu.errors import PugScenarioError
from pugu.kb.check_index import (
    Index,
    elements_of,
    error,
    name_span,
    suggest,
    updates_of,
    warning,
)
from pugu.kb.diagnostics import Diagnostic
from pugu.lang.span import Span
from pugu.lang.syntax import (
    ConceptDef,
    MotiveDef,
    Pattern,
    ProcessDef,
    ScenarioDef,
    SkillDef,
    Sym,
)
from pugu.settings import SETTINGS, Settings, apply_settings


def check_scenario(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    """Every scenario-dependent diagnostic for `scenario` over `index`."""
    return [
        *_check_settings(index, scenario),
        *_check_percepts(scenario),
        *_check_controls(index, scenario),
        *_check_attributes(index, scenario),
        *_check_changes(index, scenario),
        *_check_types(index, scenario),
        *_check_goal_entities(scenario),
        *_check_attribute_numbers(index, scenario),
        *_check_unused_concepts(index, scenario),
    ]


def _check_settings(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    declared = {name: p.value for name, p in index.parameters.items()}
    base = Settings(parameters=declared)
    out: list[Diagnostic] = []
    for setting in scenario.settings:
        if setting.name not in SETTINGS and setting.name not in declared:
            known = [*SETTINGS, *sorted(declared)]
            out.append(
                error(
                    "E113",
                    f"unknown setting {setting.name}: expected a setting or a "
                    f"declared parameter, one of {', '.join(known)}"
                    f"{suggest(setting.name, known)}",
                    name_span(setting.span, setting.name),
                )
            )
            continue
        try:
            apply_settings(
                base, [(setting.name, setting.value, setting.span)], from_file=True
            )
        except PugScenarioError as problem:
            out.append(error("E114", problem.message, setting.span))
    return out


def _check_percepts(scenario: ScenarioDef) -> list[Diagnostic]:
    first: dict[str, Span] = {}
    out: list[Diagnostic] = []
    for percept in scenario.percepts:
        span = name_span(percept.span, percept.ident)
        if percept.ident in first:
            out.append(
                error(
                    "E115",
                    f"duplicate percept {percept.ident} (first at "
                    f"{first[percept.ident].location()}): expected each entity once",
                    span,
                )
            )
        else:
            first[percept.ident] = span
    return out


def _check_controls(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    declared = {(c.kind, c.attr) for c in scenario.controls}
    out: list[Diagnostic] = []
    for label, rule in index.rules():
        if not isinstance(rule, SkillDef):
            continue
        for update in rule.control:
            for attr, _ in update.values:
                if (update.kind, attr) in declared:
                    continue
                out.append(
                    warning(
                        "W204",
                        f"{label} sets ^{attr} of {update.kind}, which the "
                        f"scenario's :controls do not declare: expected "
                        f"({update.kind} ^{attr} (LOW HIGH)) in :controls",
                        name_span(update.span, f"^{attr}"),
                    )
                )
    return out


def provided_attributes(index: Index, scenario: ScenarioDef) -> dict[str, set[str]]:
    """For each entity type, the attributes percepts, controls or updates give it."""
    provided: dict[str, set[str]] = {}
    for percept in scenario.percepts:
        provided.setdefault(percept.kind, {"id"}).update(a for a, _ in percept.attrs)
    for control in scenario.controls:
        provided.setdefault(control.kind, {"id"}).add(control.attr)
    for _, rule in index.rules():
        for update in updates_of(rule):
            provided.setdefault(update.kind, {"id"}).update(a for a, _ in update.values)
    return provided


def _entity_patterns(index: Index) -> Iterable[tuple[str, Pattern]]:
    """Every pattern that matches percepts: elements, and conditions on types."""
    for label, rule in index.rules():
        for pattern in elements_of(rule):
            yield label, pattern
        for pattern in rule.conditions:
            if not pattern.negated and pattern.name not in index.concepts:
                yield label, pattern


def _check_attributes(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    provided = provided_attributes(index, scenario)
    perceived = {p.kind for p in scenario.percepts}
    out: list[Diagnostic] = []
    for label, pattern in _entity_patterns(index):
        if pattern.name not in perceived:
            continue
        have = provided[pattern.name]
        for attr, _ in pattern.attrs:
            if attr in have:
                continue
            known = ", ".join(f"^{a}" for a in sorted(have - {"id"}))
            out.append(
                warning(
                    "W202",
                    f"{label} can never match: no {pattern.name} percept has "
                    f"^{attr}: expected one of {known}{suggest(attr, have)}",
                    name_span(pattern.span, f"^{attr}"),
                )
            )
    return out


def _check_changes(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    """A process changing an attribute its type's percepts and controls lack.

    Such a change reaches no entity (a misspelt ``^batery`` where the
    percepts say ``^battery``): the attribute the process meant is left as
    it was.
    """
    given: dict[str, set[str]] = {}
    for percept in scenario.percepts:
        given.setdefault(percept.kind, {"id"}).update(a for a, _ in percept.attrs)
    for control in scenario.controls:
        if control.kind in given:
            given[control.kind].add(control.attr)
    out: list[Diagnostic] = []
    for label, rule in index.rules():
        if not isinstance(rule, ProcessDef):
            continue
        for update in rule.changes:
            have = given.get(update.kind)
            if have is None:
                continue
            for attr, _ in update.values:
                if attr in have:
                    continue
                known = ", ".join(f"^{a}" for a in sorted(have - {"id"}))
                out.append(
                    warning(
                        "W212",
                        f"{label} changes ^{attr}, which no {update.kind} percept "
                        f"or control has: expected one of {known}"
                        f"{suggest(attr, have)}",
                        name_span(update.span, f"^{attr}"),
                    )
                )
    return out


def _check_types(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    present = {p.kind for p in scenario.percepts} | {c.kind for c in scenario.controls}
    mentions: Counter[str] = Counter()
    for _, rule in index.rules():
        names = {p.name for p in (*elements_of(rule), *rule.conditions)}
        mentions.update(names | {u.kind for u in updates_of(rule)})
    out: list[Diagnostic] = []
    for label, rule in index.rules():
        for pattern in elements_of(rule):
            if pattern.name in present or mentions[pattern.name] > 1:
                continue
            out.append(
                warning(
                    "W203",
                    f"{label} can never match: no percept or control has type "
                    f"{pattern.name} and no other rule mentions it: expected a "
                    f"percept type{suggest(pattern.name, present)}",
                    name_span(pattern.span, pattern.name),
                )
            )
    return out


def _check_goal_entities(scenario: ScenarioDef) -> list[Diagnostic]:
    """A goal naming an entity no percept has, as its id or a symbol value.

    A symbol among a percept's attribute values (``^from N1``) names an
    entity too: concepts may relate it without a percept of its own.
    """
    entities = {p.ident for p in scenario.percepts}
    entities.update(
        v for p in scenario.percepts for _, v in p.attrs if isinstance(v, str)
    )
    out: list[Diagnostic] = []
    for goal in scenario.goals:
        for term in goal.ids:
            if isinstance(term, Sym) and term.name not in entities:
                out.append(
                    warning(
                        "W209",
                        f"goal {goal.name} names {term.name}, which no percept "
                        f"has: expected an entity of :percepts"
                        f"{suggest(term.name, entities)}",
                        term.span,
                    )
                )
    return out


def _check_attribute_numbers(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    """Every ``:noise`` and ``:tolerances`` entry names a known type and attribute."""
    provided = provided_attributes(index, scenario)
    out: list[Diagnostic] = []
    for field, entries in (
        ("noise", scenario.noise),
        ("tolerances", scenario.tolerances),
    ):
        for entry in entries:
            have = provided.get(entry.kind)
            if have is None:
                what = f"type {entry.kind}, which no percept or control has"
                hint = suggest(entry.kind, provided)
            elif entry.attr not in have:
                what = f"^{entry.attr} of {entry.kind}, which no {entry.kind} has"
                hint = suggest(entry.attr, have - {"id"})
            else:
                continue
            out.append(
                error(
                    "E120",
                    f":{field} names {what}: expected an attribute of the "
                    f"scenario's entities{hint}",
                    entry.span,
                )
            )
    return out


def _check_unused_concepts(index: Index, scenario: ScenarioDef) -> list[Diagnostic]:
    local = [m for m in index.modules if m.file == scenario.span.file]
    used = {g.name for g in scenario.goals}
    for _, rule in index.rules():
        own = rule.name if isinstance(rule, ConceptDef) else None
        used.update(p.name for p in rule.conditions if p.name != own)
        if isinstance(rule, SkillDef):
            used.add(rule.target.name)
        elif isinstance(rule, MotiveDef):
            used.add(rule.name)
    out: list[Diagnostic] = []
    for module in local:
        for concept in module.concepts:
            if concept.name in used:
                continue
            used.add(concept.name)  # one warning per concept, at its first rule
            out.append(
                warning(
                    "W205",
                    f"concept {concept.name} is never used: expected a condition, "
                    "target, goal or motive naming it",
                    name_span(concept.head.span, concept.name),
                )
            )
    return out
