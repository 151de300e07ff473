"""The builder: s-expressions to frozen syntax records, one builder per form.

A knowledge file is a sequence of sections, ``(concepts RULE ...)``,
``(skills ...)``, ``(motives ...)``, ``(processes ...)``, ``(functions ...)``,
``(parameters (NAME VALUE) ...)`` and ``(positions (TYPE ^X ^Y) ...)``;
inside a section each rule is written as in the paper: ``(HEAD :field VALUE
:field VALUE ...)``. A problem file holds
one ``(scenario NAME :field VALUE ...)`` form and may hold sections too.
Every rule field has its own builder; unknown and duplicate fields are
rejected with the field's span and the list of fields the form accepts.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pugu.errors import PugDefinitionError
from pugu.lang.build_positions import build_position
from pugu.lang.build_scenario import SCENARIO_FIELDS, build_scenario, build_setting
from pugu.lang.build_terms import (
    as_list,
    as_symbol,
    build_binds,
    build_expr,
    build_field_values,
    build_params,
    build_pattern,
    build_update,
    describe,
    fail,
)
from pugu.lang.nearby import suggest
from pugu.lang.sexpr import SAtom, SExpr, SFile, SList
from pugu.lang.span import quoted
from pugu.lang.syntax import (
    ConceptDef,
    FunctionDef,
    Module,
    MotiveDef,
    MotiveKind,
    ParameterDef,
    ProcessDef,
    ScenarioDef,
    Section,
    SkillDef,
)
from pugu.records import record

FieldBuilder = Callable[[SExpr], Any]


def _many(builder: Callable[[SExpr], Any]) -> FieldBuilder:
    def build_all(sexpr: SExpr) -> tuple[Any, ...]:
        return tuple(builder(item) for item in as_list(sexpr, "a list").items)

    return build_all


def _conditions(sexpr: SExpr) -> tuple[Any, ...]:
    items = as_list(sexpr, "a list of patterns").items
    return tuple(build_pattern(item, negatable=True) for item in items)


def _target(sexpr: SExpr) -> Any:
    return build_pattern(sexpr, negatable=True)


def _motive_kind(sexpr: SExpr) -> MotiveKind:
    choices = ", ".join(kind.value for kind in MotiveKind)
    text = sexpr.text if isinstance(sexpr, SAtom) else ""
    try:
        return MotiveKind(text)
    except ValueError:
        raise fail(f"bad :type {describe(sexpr)}", f"one of {choices}", sexpr) from None


def _violation(sexpr: SExpr) -> bool:
    text = sexpr.text if isinstance(sexpr, SAtom) else ""
    if text not in ("t", "nil"):
        raise fail(f"bad :violation {describe(sexpr)}", "t or nil", sexpr)
    return text == "t"


_RULE_FIELDS: dict[str, FieldBuilder] = {
    "elements": _many(build_pattern),
    "conditions": _conditions,
    "binds": build_binds,
    "tests": _many(build_expr),
    "veracity": build_expr,
    "control": _many(build_update),
    "integral": _many(build_update),
    "derivative": _many(build_update),
    "target": _target,
    "function": build_expr,
    "type": _motive_kind,
    "violation": _violation,
    "changes": _many(build_update),
    "value": build_expr,
}


@record
class _FormSpec:
    """What a rule form accepts: its fields, which are required, its noun."""

    noun: str
    fields: tuple[str, ...]
    required: tuple[str, ...]


_SPECS = {
    Section.CONCEPTS: _FormSpec(
        "concept", ("elements", "conditions", "binds", "tests", "veracity"), ()
    ),
    Section.SKILLS: _FormSpec(
        "skill",
        (
            "elements",
            "conditions",
            "binds",
            "tests",
            "control",
            "integral",
            "derivative",
            "target",
        ),
        ("target",),
    ),
    Section.MOTIVES: _FormSpec(
        "motive",
        ("conditions", "binds", "tests", "function", "type", "violation"),
        ("function", "type"),
    ),
    Section.PROCESSES: _FormSpec(
        "process",
        ("elements", "conditions", "binds", "tests", "changes"),
        ("changes",),
    ),
    Section.FUNCTIONS: _FormSpec("function", ("binds", "value"), ("value",)),
}


def form_fields() -> dict[str, tuple[str, ...]]:
    """The fields each form accepts, by noun (concept ... function, scenario)."""
    fields = {spec.noun: spec.fields for spec in _SPECS.values()}
    fields["scenario"] = SCENARIO_FIELDS
    return fields


def build_fields(form: SList, spec: _FormSpec, label: str) -> dict[str, Any]:
    """The ``:field VALUE`` pairs after a rule's head, checked against `spec`."""
    builders = {name: _RULE_FIELDS[name] for name in spec.fields}
    values = build_field_values(form.items[1:], builders, label)
    for name in spec.required:
        if name not in values:
            raise fail(f"{label} has no :{name}", f"a :{name} field", form.items[0])
    return values


def _rule_form(sexpr: SExpr, spec: _FormSpec) -> tuple[SList, SList]:
    form = as_list(sexpr, f"a {spec.noun} (HEAD :field VALUE ...)")
    if not form.items:
        raise fail(f"empty {spec.noun}", f"a {spec.noun} (HEAD :field VALUE ...)", form)
    head = as_list(form.items[0], f"the {spec.noun}'s head in parentheses")
    if not head.items:
        raise fail(f"empty {spec.noun} head", "(NAME ...)", head)
    return form, head


def build_concept(sexpr: SExpr) -> ConceptDef:
    """``((pred ^id (?x ?y) ^attr ?v) :elements ... :veracity EXPR)``."""
    spec = _SPECS[Section.CONCEPTS]
    form, head = _rule_form(sexpr, spec)
    pattern = build_pattern(head)
    values = build_fields(form, spec, f"concept {pattern.name}")
    return ConceptDef(head=pattern, span=form.span, **values)


def build_skill(sexpr: SExpr) -> SkillDef:
    """``((name ?x ?y) :elements ... :control ... :target PATTERN)``."""
    spec = _SPECS[Section.SKILLS]
    form, head = _rule_form(sexpr, spec)
    name = as_symbol(head.items[0], "a skill name")
    params = build_params(head.items[1:])
    values = build_fields(form, spec, f"skill {name}")
    return SkillDef(name=name, params=params, span=form.span, **values)


def build_motive(sexpr: SExpr) -> MotiveDef:
    """``((pred ^id (?x ?y)) :conditions ... :function EXPR :type KIND)``."""
    spec = _SPECS[Section.MOTIVES]
    form, head = _rule_form(sexpr, spec)
    pattern = build_pattern(head)
    values = build_fields(form, spec, f"motive {pattern.name}")
    values["kind"] = values.pop("type")
    if values.get("violation") and values["kind"] is MotiveKind.ACHIEVEMENT:
        raise fail(
            f"motive {pattern.name} is an achievement with :violation t",
            ":violation on a maintenance motive only",
            form,
        )
    return MotiveDef(head=pattern, span=form.span, **values)


def build_process(sexpr: SExpr) -> ProcessDef:
    """``((name ?x ?y) :elements ... :changes ((type ^id ?x ^attr EXPR)))``."""
    spec = _SPECS[Section.PROCESSES]
    form, head = _rule_form(sexpr, spec)
    name = as_symbol(head.items[0], "a process name")
    params = build_params(head.items[1:])
    values = build_fields(form, spec, f"process {name}")
    return ProcessDef(name=name, params=params, span=form.span, **values)


def build_function(sexpr: SExpr) -> FunctionDef:
    """``((name ?x ?y) :binds (...) :value EXPR)``."""
    spec = _SPECS[Section.FUNCTIONS]
    form, head = _rule_form(sexpr, spec)
    name = as_symbol(head.items[0], "a function name")
    params = build_params(head.items[1:])
    values = build_fields(form, spec, f"function {name}")
    return FunctionDef(name=name, params=params, span=form.span, **values)


def build_parameter(sexpr: SExpr) -> ParameterDef:
    """``(NAME VALUE)`` in the parameters section, used as ``$NAME``."""
    setting = build_setting(sexpr)
    return ParameterDef(name=setting.name, value=setting.value, span=setting.span)


_SECTIONS: dict[Section, Callable[[SExpr], Any]] = {
    Section.PARAMETERS: build_parameter,
    Section.FUNCTIONS: build_function,
    Section.CONCEPTS: build_concept,
    Section.SKILLS: build_skill,
    Section.MOTIVES: build_motive,
    Section.PROCESSES: build_process,
    Section.POSITIONS: build_position,
}


@record
class Document:
    """What one file holds: its knowledge sections and at most one scenario."""

    module: Module
    scenario: ScenarioDef | None


def build_document(sfile: SFile) -> Document:
    """Build every top-level form of a file into its syntax records.

    The first form that cannot be built raises its `PugDefinitionError`.
    """
    return _build(sfile, None)


@record
class Built:
    """A file built past its bad forms: what could be built, and the errors.

    `whole` says that no concept, function or parameter was left out, so
    that checking the rest cannot report a name as unknown because its
    definition was the bad form.
    """

    document: Document
    errors: tuple[PugDefinitionError, ...]
    whole: bool


def build_recovering(sfile: SFile) -> Built:
    """Build what can be built of a file, every bad form an error of its own.

    A form that cannot be built (a rule, a scenario, a whole top-level form
    when its section is not known) is left out and the next is built, so a
    file with several structural errors reports them all (``pugu check``).
    """
    errors: list[PugDefinitionError] = []
    left_out: list[Section | None] = []
    document = _build(sfile, _Recovery(errors, left_out))
    named = {Section.CONCEPTS, Section.FUNCTIONS, Section.PARAMETERS, None}
    return Built(document, tuple(errors), not named.intersection(left_out))


class _Recovery:
    """Where `_build` puts the errors it recovers from, with their sections."""

    __slots__ = ("errors", "left_out")

    def __init__(
        self, errors: list[PugDefinitionError], left_out: list[Section | None]
    ) -> None:
        self.errors = errors
        self.left_out = left_out

    def note(self, error: PugDefinitionError, section: Section | None) -> None:
        self.errors.append(error)
        self.left_out.append(section)


def _build(sfile: SFile, recovery: _Recovery | None) -> Document:
    """`build_document`; with `recovery`, bad forms are noted and left out."""
    found: dict[Section, list[Any]] = {section: [] for section in Section}
    scenario: ScenarioDef | None = None
    for form in sfile.forms:
        try:
            built = _top_form(form, scenario is not None)
        except PugDefinitionError as error:
            if recovery is None:
                raise
            recovery.note(error, None)
            continue
        if isinstance(built, ScenarioDef):
            scenario = built
            continue
        section, slist = built
        for item in slist.items[1:]:
            try:
                found[section].append(_SECTIONS[section](item))
            except PugDefinitionError as error:
                if recovery is None:
                    raise
                recovery.note(error, section)
    module = Module(
        file=sfile.span.file,
        parameters=tuple(found[Section.PARAMETERS]),
        functions=tuple(found[Section.FUNCTIONS]),
        concepts=tuple(found[Section.CONCEPTS]),
        skills=tuple(found[Section.SKILLS]),
        motives=tuple(found[Section.MOTIVES]),
        processes=tuple(found[Section.PROCESSES]),
        positions=tuple(found[Section.POSITIONS]),
    )
    return Document(module, scenario)


def _top_form(form: SExpr, have_scenario: bool) -> ScenarioDef | tuple[Section, SList]:
    """A top-level form: the scenario built, or a section and its list."""
    slist = as_list(form, "a section such as (concepts ...) or (scenario ...)")
    if not slist.items:
        raise fail("empty top-level form ()", "(SECTION ...)", slist)
    word = as_symbol(slist.items[0], "a section name")
    if word == "scenario":
        if have_scenario:
            raise fail("second scenario in one file", "one scenario per file", slist)
        return build_scenario(slist)
    return _section(word, slist), slist


def _section(word: str, form: SList) -> Section:
    try:
        return Section(word)
    except ValueError:
        names = ", ".join(section.value for section in Section)
        raise fail(
            f"unknown section {quoted(word)}",
            f"one of {names}, scenario"
            f"{suggest(word, [*(section.value for section in Section), 'scenario'])}",
            form.items[0],
        ) from None
