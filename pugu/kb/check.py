"""The checker: every semantic problem of a set of documents, errors and warnings.

`check_documents` takes the built documents of one load (knowledge files in
order, then the file named on the command line, which may hold a scenario)
and returns all diagnostics at once, sorted by file order, line and column.
It runs before compilation, so it must find everything the compiler would
reject (unknown functions, arity, recursion) as diagnostics of its own.
`error_code` gives the code under which ``pugu check`` reports an error of
the reader, the builder or the loader.

Policy on unused and unreachable rules: a knowledge file is a library shared
by scenarios, so nothing is reported merely because a scenario does not use
it. Warnings about rules that can never match, and about unused concepts,
are given only when a scenario is checked, and an unused concept only when
the problem file defines it (see `pugu.kb.check_scenario`). Unused functions
and parameters are reported always: nothing outside the knowledge can call
them.

Codes (stable; scripts may rely on them):

====  =====================  ==============================================
Code  Name                   Meaning
====  =====================  ==============================================
E001  syntax                 the reader rejected the text
E002  definition             the builder rejected a form (unknown or
                             duplicate field, bad ``:type``, ...)
E003  unreadable             a file is missing or unreadable
E004  resource-limit         a file is too big or nested too deep
E101  unbound-variable       a ``?variable`` used where nothing binds it
E102  unknown-function       a call to neither a builtin nor a function
E103  wrong-arity            a call with the wrong number of arguments
E104  recursive-function     functions that call themselves (the cycle named)
E105  builtin-name           a function named like a builtin or special form
E106  duplicate-name         a skill, process, function or parameter twice
E107  unknown-concept        ``:conditions``, ``:target``, a goal or a
                             motive naming no concept
E108  concept-in-elements    ``:elements`` naming a concept, not a type
E109  misplaced-mismatch     ``$MISMATCH`` outside a skill's ``:control``
                             (a gain may not use it)
E110  unknown-parameter      ``$name`` that no parameter declares
E111  symbol-as-number       arithmetic on a symbol constant
E112  negation-cycle         a concept depending on its own negation
E113  unknown-setting        a scenario setting no one declares
E114  bad-setting-value      a setting value of the wrong kind or range
E115  duplicate-percept      two percepts with one ``^id``
E116  id-count               a belief pattern with the wrong number of ids
E117  expression-depth       an expression nested past the compiler's limit
E118  call-depth             a chain of function calls past the compiler's
                             limit of 100
E119  gain-without-control   a skill's ``:integral`` or ``:derivative`` gain
                             for an attribute its ``:control`` does not set,
                             or a second gain for one attribute in one field
E120  unknown-attribute      a ``:noise`` or ``:tolerances`` entry naming a
                             type or attribute no entity has
E121  symbol-value           a motive's ``:function`` or a concept's
                             ``:veracity`` that is a bare symbol
E122  duplicate-position     a type's ``(positions ...)`` declared twice
E123  misplaced-distribution a ``gaussian`` or ``uniform`` that is not the
                             whole value of a :control or :changes attribute
W201  unbound-parameter      a skill or process parameter no pattern binds
W202  missing-attribute      a pattern needing an attribute no percept has
W203  unknown-type           an ``:elements`` type nothing else mentions
W204  undeclared-control     a ``:control`` attribute the scenario's
                             ``:controls`` do not declare
W205  unused-concept         a problem file's concept that nothing uses
W206  unused-function        a function nothing calls
W207  unused-parameter       a parameter no expression uses
W208  negated-percept        ``(not (TYPE ...))`` on a percept type, which
                             is tested against beliefs and always holds
W209  unknown-entity         a goal naming an entity no percept has
W210  missing-head-attribute a pattern asking a concept for an attribute
                             its head does not give
W211  negated-attribute      an attribute in ``(not (CONCEPT ...))``, which
                             is not matched: negation tests the ids alone
W212  unknown-change         a process's ``:changes`` attribute that no
                             percept or control of its type has
W213  id-count-differs       rules of one concept relating different numbers
                             of ids
W214  target-variable        a skill's ``:target`` id that is a variable but
                             not one of its parameters
W215  unknown-position-type  a position declared for a type nothing
                             mentions
W216  position-value         a percept of a declared type without a number
                             at a declared position attribute
====  =====================  ==============================================
"""

from __future__ import annotations

from collections.abc import Sequence

from pugu.errors import (
    PugDefinitionError,
    PugError,
    PugResourceError,
    PugScenarioError,
    PugSyntaxError,
)
from pugu.expr.builtins import BUILTINS, SPECIAL_FORMS
from pugu.kb.check_forms import check_concept_ids, check_forms
from pugu.kb.check_gains import check_gains
from pugu.kb.check_graph import (
    check_call_depth,
    check_negation_cycles,
    check_recursion,
)
from pugu.kb.check_index import (
    Index,
    RuleDef,
    elements_of,
    error,
    name_span,
    rule_expressions,
    suggest,
    walk,
    warning,
)
from pugu.kb.check_positions import check_positions
from pugu.kb.check_scenario import check_scenario
from pugu.kb.check_scope import check_function_scope, check_rule_scope
from pugu.kb.diagnostics import Diagnostic
from pugu.lang.build import Document
from pugu.lang.span import Span
from pugu.lang.syntax import (
    Call,
    ConceptDef,
    FunctionDef,
    MotiveDef,
    Pattern,
    SkillDef,
    Special,
)

_ERROR_CODES: tuple[tuple[type[PugError], str], ...] = (
    (PugSyntaxError, "E001"),
    (PugDefinitionError, "E002"),
    (PugScenarioError, "E003"),
    (PugResourceError, "E004"),
)


def error_code(problem: PugError) -> str:
    """The diagnostic code for an error raised while reading or building."""
    for kind, code in _ERROR_CODES:
        if isinstance(problem, kind):
            return code
    return "E002"


def check_documents(documents: Sequence[Document]) -> list[Diagnostic]:
    """Every diagnostic for `documents` (load order), sorted by file, line, column."""
    index = Index.of(documents)
    found = [
        *check_duplicates(index),
        *check_builtin_names(index),
        *check_references(index),
        *check_forms(index),
        *check_concept_ids(index),
        *check_recursion(index),
        *check_call_depth(index),
        *check_negation_cycles(index),
        *check_unused(index),
        *check_gains(index),
        *check_positions(index),
    ]
    for label, rule in index.rules():
        found.extend(check_rule_scope(label, rule, index))
    for module in index.modules:
        for function in module.functions:
            found.extend(check_function_scope(function, index))
    if index.scenario is not None:
        found.extend(check_scenario(index, index.scenario))
    return sort_diagnostics(found, index.file_order())


def sort_diagnostics(
    diagnostics: Sequence[Diagnostic], file_order: dict[str, int]
) -> list[Diagnostic]:
    """`diagnostics` by file order, line and column; spanless ones last."""

    def key(d: Diagnostic) -> tuple[int, str, int, int, str, str]:
        if d.span is None:
            return (len(file_order) + 1, "", 0, 0, d.code, d.message)
        rank = file_order.get(d.span.file, len(file_order))
        return (rank, d.span.file, d.span.line, d.span.col, d.code, d.message)

    return sorted(diagnostics, key=key)


def check_duplicates(index: Index) -> list[Diagnostic]:
    """Skills, processes, functions and parameters must be unique across files."""
    out: list[Diagnostic] = []
    seen: dict[tuple[str, str], Span] = {}
    for module in index.modules:
        named = [
            *(("skill", s.name, s.span) for s in module.skills),
            *(("process", p.name, p.span) for p in module.processes),
            *(("function", f.name, f.span) for f in module.functions),
            *(("parameter", p.name, p.span) for p in module.parameters),
        ]
        for noun, name, span in named:
            at = name_span(span, name)
            first = seen.setdefault((noun, name), at)
            if first is at:
                continue
            out.append(
                error(
                    "E106",
                    f"duplicate {noun} {name} (first defined at "
                    f"{first.location()}): expected each {noun} name once",
                    at,
                )
            )
    return out


def check_builtin_names(index: Index) -> list[Diagnostic]:
    """A function may not take the name of a builtin or a special form."""
    reserved = {*BUILTINS, *SPECIAL_FORMS, "t"}
    return [
        error(
            "E105",
            f"function {function.name} has the name of a builtin: expected a "
            "name that is not a builtin or special form (cond, if, t)",
            name_span(function.span, function.name),
        )
        for module in index.modules
        for function in module.functions
        if function.name in reserved
    ]


def check_references(index: Index) -> list[Diagnostic]:
    """Names in patterns: elements name types, the rest name concepts."""
    out: list[Diagnostic] = []
    for label, rule in index.rules():
        for pattern in elements_of(rule):
            if pattern.name in index.concepts:
                out.append(_concept_in_elements(pattern, label))
        for pattern in rule.conditions:
            out.extend(_check_condition(pattern, label, index))
        if isinstance(rule, SkillDef):
            out.extend(_check_belief(rule.target, f":target of {label}", index))
        if isinstance(rule, MotiveDef):
            out.extend(_check_belief(rule.head, f"the head of {label}", index))
    if index.scenario is not None:
        where = f":goals of scenario {index.scenario.name}"
        for goal in index.scenario.goals:
            out.extend(_check_belief(goal, where, index))
    return out


def _concept_in_elements(pattern: Pattern, label: str) -> Diagnostic:
    return error(
        "E108",
        f"concept {pattern.name} in :elements of {label}: expected a percept "
        "type, since :elements match percepts (name concepts in :conditions)",
        name_span(pattern.span, pattern.name),
    )


def _check_condition(pattern: Pattern, label: str, index: Index) -> list[Diagnostic]:
    where = f":conditions of {label}"
    if pattern.name in index.concepts:
        return _check_belief(pattern, where, index)
    span = name_span(pattern.span, pattern.name)
    if pattern.name not in index.types:
        names = [*index.concepts, *index.types]
        return [
            error(
                "E107",
                f"unknown concept {pattern.name} in {where}: expected a concept "
                f"or a percept type{suggest(pattern.name, names)}",
                span,
            )
        ]
    if pattern.negated:
        return [
            warning(
                "W208",
                f"(not ({pattern.name} ...)) in {where} always holds: negated "
                f"conditions test beliefs, and {pattern.name} is a percept type: "
                "expected a concept",
                span,
            )
        ]
    return []


def _check_belief(pattern: Pattern, where: str, index: Index) -> list[Diagnostic]:
    """A pattern over beliefs must name a concept, with its ids and attributes."""
    span = name_span(pattern.span, pattern.name)
    rules = index.concepts.get(pattern.name)
    if rules is None and pattern.name in index.types:
        return [
            error(
                "E107",
                f"{pattern.name} in {where} is a percept type, not a concept: "
                "expected a concept of the (concepts ...) section",
                span,
            )
        ]
    if rules is None:
        return [
            error(
                "E107",
                f"unknown concept {pattern.name} in {where}: expected a concept of "
                f"the (concepts ...) section{suggest(pattern.name, index.concepts)}",
                span,
            )
        ]
    counts = sorted({len(rule.head.ids) for rule in rules})
    out: list[Diagnostic] = []
    if len(pattern.ids) not in counts:
        found = len(pattern.ids)
        expected = " or ".join(str(count) for count in counts)
        out.append(
            error(
                "E116",
                f"{pattern.name} in {where} has {found} {_ids(found)}, but the "
                f"concept relates {expected}: expected ^id with {expected} "
                f"{_ids(counts[-1])}",
                span,
            )
        )
    if pattern.negated:
        out.extend(_check_negated_attributes(pattern, where))
    else:
        out.extend(_check_head_attributes(pattern, where, rules))
    return out


def _check_negated_attributes(pattern: Pattern, where: str) -> list[Diagnostic]:
    """A negated pattern's attributes are not matched: say so where each is."""
    return [
        warning(
            "W211",
            f"^{attr} in (not ({pattern.name} ...)) in {where} is not matched: a "
            "negated pattern holds when no belief with its ids holds, whatever "
            "its attributes: expected the ids alone",
            name_span(pattern.span, f"^{attr}"),
        )
        for attr, _ in pattern.attrs
    ]


def _check_head_attributes(
    pattern: Pattern, where: str, rules: Sequence[ConceptDef]
) -> list[Diagnostic]:
    given = {attr for rule in rules for attr, _ in rule.head.attrs}
    out: list[Diagnostic] = []
    for attr, _ in pattern.attrs:
        if attr in given:
            continue
        known = ", ".join(f"^{a}" for a in sorted(given)) or "no attributes"
        out.append(
            warning(
                "W210",
                f"{pattern.name} in {where} can never match: the concept's head "
                f"gives no ^{attr}: expected {known}",
                name_span(pattern.span, f"^{attr}"),
            )
        )
    return out


def _ids(count: int) -> str:
    return "id" if count == 1 else "ids"


def check_unused(index: Index) -> list[Diagnostic]:
    """Functions nothing calls (but themselves) and parameters nothing reads."""
    calls: set[str] = set()
    specials: set[str] = set()
    forms: list[RuleDef | FunctionDef] = [rule for _, rule in index.rules()]
    forms.extend(f for m in index.modules for f in m.functions)
    for form in forms:
        owner = form.name if isinstance(form, FunctionDef) else None
        for node in (n for e in rule_expressions(form) for n in walk(e)):
            if isinstance(node, Call) and node.op != owner:
                calls.add(node.op)
            elif isinstance(node, Special):
                specials.add(node.name)
    out = [
        warning(
            "W206",
            f"function {name} is never called: expected a call from a rule or "
            "another function, or no definition",
            name_span(function.span, name),
        )
        for name, function in index.functions.items()
        if name not in calls
    ]
    out.extend(
        warning(
            "W207",
            f"parameter {name} is never used: expected ${name} in an "
            "expression, or no declaration",
            name_span(parameter.span, name),
        )
        for name, parameter in index.parameters.items()
        if name not in specials
    )
    return out
