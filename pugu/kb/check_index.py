"""What the checker knows about a set of documents, and small shared helpers.

`Index` collects, once, the names every check consults: the concepts and
their rules, the knowledge file's functions and parameters, the percept types
that rules, updates and the scenario mention, and the scenario itself. The
helpers build diagnostics, narrow a form's span to a name inside it, walk
expressions without recursion (nesting may reach the reader's limit of 1,000
levels, past Python's own stack) and suggest near misses.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence

from pugu.kb.diagnostics import Diagnostic, Severity
from pugu.lang.build import Document
from pugu.lang.nearby import MAX_SUGGESTION_CANDIDATES as MAX_SUGGESTION_CANDIDATES
from pugu.lang.nearby import suggest as suggest
from pugu.lang.span import Span
from pugu.lang.syntax import (
    Call,
    ConceptDef,
    Cond,
    Expr,
    FunctionDef,
    If,
    Module,
    MotiveDef,
    ParameterDef,
    Pattern,
    ProcessDef,
    ScenarioDef,
    SkillDef,
    Update,
    Var,
)
from pugu.records import record

RuleDef = ConceptDef | SkillDef | MotiveDef | ProcessDef
"""The four rule forms that match patterns (paper 3.1)."""


@record
class Index:
    """The names a set of documents defines and mentions, in load order."""

    modules: tuple[Module, ...]
    scenario: ScenarioDef | None
    concepts: Mapping[str, tuple[ConceptDef, ...]]
    functions: Mapping[str, FunctionDef]
    parameters: Mapping[str, ParameterDef]
    types: frozenset[str]

    @staticmethod
    def of(documents: Sequence[Document]) -> Index:
        """Index `documents`; for a repeated name the first definition wins."""
        modules = tuple(d.module for d in documents)
        scenarios = [d.scenario for d in documents if d.scenario is not None]
        scenario = scenarios[-1] if scenarios else None
        concepts: dict[str, list[ConceptDef]] = {}
        for concept in (c for m in modules for c in m.concepts):
            concepts.setdefault(concept.name, []).append(concept)
        functions: dict[str, FunctionDef] = {}
        parameters: dict[str, ParameterDef] = {}
        for module in modules:
            for function in module.functions:
                functions.setdefault(function.name, function)
            for parameter in module.parameters:
                parameters.setdefault(parameter.name, parameter)
        return Index(
            modules=modules,
            scenario=scenario,
            concepts={name: tuple(rules) for name, rules in concepts.items()},
            functions=functions,
            parameters=parameters,
            types=frozenset(_mentioned_types(modules, scenario)),
        )

    def rules(self) -> Iterator[tuple[str, RuleDef]]:
        """Every rule with its label (``skill move-to``), in load order."""
        for module in self.modules:
            yield from module_rules(module)

    def file_order(self) -> dict[str, int]:
        """The position of each file in load order, for sorting diagnostics."""
        order: dict[str, int] = {}
        for module in self.modules:
            order.setdefault(module.file, len(order))
        return order


def module_rules(module: Module) -> Iterator[tuple[str, RuleDef]]:
    """The rules of one module with their labels, section by section."""
    for concept in module.concepts:
        yield f"concept {concept.name}", concept
    for skill in module.skills:
        yield f"skill {skill.name}", skill
    for motive in module.motives:
        yield f"motive {motive.name}", motive
    for process in module.processes:
        yield f"process {process.name}", process


def elements_of(rule: RuleDef) -> tuple[Pattern, ...]:
    """The ``:elements`` of a rule (motives have none)."""
    return () if isinstance(rule, MotiveDef) else rule.elements


def updates_of(rule: RuleDef) -> tuple[Update, ...]:
    """A skill's ``:control`` (and gains) or a process's ``:changes`` clauses."""
    if isinstance(rule, SkillDef):
        return rule.control + rule.integral + rule.derivative
    if isinstance(rule, ProcessDef):
        return rule.changes
    return ()


def _mentioned_types(
    modules: Iterable[Module], scenario: ScenarioDef | None
) -> set[str]:
    types: set[str] = set()
    for module in modules:
        for _, rule in module_rules(module):
            types.update(p.name for p in elements_of(rule))
            types.update(u.kind for u in updates_of(rule))
    if scenario is not None:
        types.update(p.kind for p in scenario.percepts)
        types.update(c.kind for c in scenario.controls)
    return types


def rule_expressions(rule: RuleDef | FunctionDef) -> Iterator[Expr]:
    """Every top-level expression of a rule or function, in field order."""
    for _, expr in rule.binds:
        yield expr
    if isinstance(rule, FunctionDef):
        yield rule.value
        return
    yield from rule.tests
    if isinstance(rule, ConceptDef) and rule.veracity is not None:
        yield rule.veracity
    if isinstance(rule, MotiveDef):
        yield rule.function
    for update in updates_of(rule):
        yield from (expr for _, expr in update.values)


def walk(expr: Expr) -> Iterator[Expr]:
    """`expr` and every expression inside it, without recursion."""
    for node, _ in walk_depth(expr):
        yield node


def walk_depth(expr: Expr) -> Iterator[tuple[Expr, int]]:
    """Every node of `expr` with its nesting depth (`expr` itself is at 1)."""
    stack: list[tuple[Expr, int]] = [(expr, 1)]
    while stack:
        node, depth = stack.pop()
        yield node, depth
        children: list[Expr] = []
        match node:
            case Call(args=args):
                children.extend(args)
            case Cond(clauses=clauses, default=default):
                for test, value in clauses:
                    children.extend((test, value))
                if default is not None:
                    children.append(default)
            case If(test=test, then=then, orelse=orelse):
                children.extend((test, then, orelse))
            case _:
                pass
        stack.extend((child, depth + 1) for child in reversed(children))


def pattern_vars(pattern: Pattern) -> list[Var]:
    """The ``?variables`` of a pattern: ids first, then attributes."""
    terms = [*pattern.ids, *(term for _, term in pattern.attrs)]
    return [term for term in terms if isinstance(term, Var)]


def error(code: str, message: str, span: Span | None) -> Diagnostic:
    """An error diagnostic."""
    return Diagnostic(Severity.ERROR, code, message, span)


def warning(code: str, message: str, span: Span | None) -> Diagnostic:
    """A warning diagnostic."""
    return Diagnostic(Severity.WARNING, code, message, span)


def name_span(span: Span, name: str) -> Span:
    """The span of the first token `name` within `span`, else `span` itself.

    Forms keep only their whole span; this points a caret at the name a
    message is about (the ``move-to`` of ``((move-to ?r ?o) ...``).
    """
    start = span.col - 1
    for number in range(span.line, span.end_line + 1):
        found = _token_at(span.source.line(number), name, start)
        if found >= 0:
            col = found + 1
            return Span(span.source, number, col, number, col + len(name))
        start = 0
    return span


def _token_at(line: str, name: str, start: int) -> int:
    """Where `name` first stands as a whole token in `line` from `start`, or -1.

    A token starts the line or follows a space or ``(``, and ends the line or
    precedes a space or a parenthesis. A string search, not a regular
    expression per name: a scenario with many percepts asks this per percept.
    """
    if not name:
        return -1
    found = line.find(name, start)
    while found >= 0:
        before = line[found - 1] if found else " "
        end = found + len(name)
        after = line[end] if end < len(line) else " "
        if (before.isspace() or before == "(") and (after.isspace() or after in "()"):
            return found
        found = line.find(name, found + 1)
    return -1
