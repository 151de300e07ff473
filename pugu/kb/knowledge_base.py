"""The knowledge base: validated rules in runtime form, with their indexes.

`compile_knowledge` turns the syntax of one or more knowledge modules into a
`KnowledgeBase`: every pattern split into slots, every expression compiled
once (with the parameter values in force), and indexes by concept name and
by the predicate a skill targets, which inference, the motion planner and
the task planner use. The fast tier (`pugu.fast`) generates code for the
rules from the syntax each record keeps, when first asked, and keeps it in
the knowledge base's `memo`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import field
from types import MappingProxyType
from typing import TypeVar

from pugu.expr.builtins import DISTRIBUTIONS
from pugu.expr.compile import Evaluator, compile_expr
from pugu.expr.library import FunctionLibrary, build_library
from pugu.kb.model import (
    BeliefPattern,
    Concept,
    Condition,
    EntityPattern,
    Motive,
    Process,
    Rule,
    Skill,
    Slot,
    Spread,
    Update,
)
from pugu.kb.strata import Stratum, stratify
from pugu.lang import syntax as syn
from pugu.lang.syntax import Value
from pugu.records import record

T = TypeVar("T")


@record
class KnowledgeBase:
    """Concepts, skills, motives and processes in file order, plus indexes."""

    concepts: tuple[Concept, ...]
    skills: tuple[Skill, ...]
    motives: tuple[Motive, ...]
    processes: tuple[Process, ...]
    parameters: Mapping[str, Value]
    by_concept: Mapping[str, tuple[Concept, ...]] = field(repr=False)
    by_target: Mapping[str, tuple[Skill, ...]] = field(repr=False)
    strata: tuple[Stratum, ...] = field(repr=False)
    by_skill: Mapping[str, Skill] = field(default_factory=dict, repr=False)
    ordered: frozenset[str] = field(default=frozenset(), repr=False)
    """Concepts whose rules derive beliefs in key order (strata)."""
    simple: tuple[Concept, ...] = field(default=(), repr=False)
    """The concepts of the simple strata, in stratum order."""
    library: FunctionLibrary = field(
        default_factory=lambda: build_library((), {}), repr=False, compare=False
    )
    """The user functions, compiled with `parameters`."""
    memo: dict[str, object] = field(default_factory=dict, repr=False, compare=False)
    """The fast tier's generated code for this knowledge, made on first use."""

    def concept_names(self) -> frozenset[str]:
        """The predicates some concept defines."""
        return frozenset(self.by_concept)

    def skills_for(self, predicate: str) -> tuple[Skill, ...]:
        """Skills whose target (positive or negated) names `predicate`."""
        return self.by_target.get(predicate, ())

    def skill(self, name: str) -> Skill | None:
        """The skill called `name`, if any."""
        return self.by_skill.get(name)


def declared_parameters(modules: Sequence[syn.Module]) -> dict[str, Value]:
    """The parameters the modules declare, with their default values."""
    return {p.name: p.value for m in modules for p in m.parameters}


def compile_knowledge(
    modules: Sequence[syn.Module], parameters: Mapping[str, Value]
) -> KnowledgeBase:
    """Compile checked knowledge modules with the given parameter values."""
    functions = [f for m in modules for f in m.functions]
    library = build_library(functions, parameters)
    heads = [c.head.name for m in modules for c in m.concepts]
    unit = _Unit(library, parameters, frozenset(heads))
    concepts = tuple(
        unit.concept(c, i) for i, c in enumerate(c for m in modules for c in m.concepts)
    )
    skills = tuple(
        unit.skill(s, i) for i, s in enumerate(s for m in modules for s in m.skills)
    )
    motives = tuple(
        unit.motive(s, i) for i, s in enumerate(s for m in modules for s in m.motives)
    )
    processes = tuple(
        unit.process(p, i)
        for i, p in enumerate(p for m in modules for p in m.processes)
    )
    strata = stratify(concepts)
    simple = tuple(c for s in strata if s.simple for c in s.concepts)
    return KnowledgeBase(
        concepts=concepts,
        skills=skills,
        motives=motives,
        processes=processes,
        parameters=MappingProxyType(dict(parameters)),
        by_concept=_index(concepts, lambda c: c.name),
        by_target=_index(skills, lambda s: s.target.predicate),
        strata=strata,
        by_skill=MappingProxyType({s.name: s for s in reversed(skills)}),
        ordered=frozenset().union(*(s.ordered for s in strata)),
        simple=simple,
        library=library,
    )


def _index(
    items: tuple[T, ...], key: Callable[[T], str]
) -> Mapping[str, tuple[T, ...]]:
    table: dict[str, list[T]] = {}
    for item in items:
        table.setdefault(key(item), []).append(item)
    return MappingProxyType({k: tuple(v) for k, v in table.items()})


def pattern_text(pattern: syn.Pattern) -> str:
    """A pattern as written: ``(robot-at ^id (?r ?o))``, ``(not ...)``."""
    parts = [pattern.name]
    if pattern.ids:
        ids = [_term_text(t) for t in pattern.ids]
        joined = f"({' '.join(ids)})" if pattern.relation else ids[0]
        parts.append(f"^id {joined}")
    parts.extend(f"^{a} {_term_text(t)}" for a, t in pattern.attrs)
    text = f"({' '.join(parts)})"
    return f"(not {text})" if pattern.negated else text


def _term_text(term: syn.Term) -> str:
    match term:
        case syn.Var(name=name):
            return f"?{name}"
        case syn.Num(value=value):
            return repr(value)
        case syn.Sym(name=name):
            return name


def belief_pattern(pattern: syn.Pattern) -> BeliefPattern:
    """The runtime form of a belief pattern (a condition, target or goal)."""
    ids = tuple(slot("id", t) for t in pattern.ids)
    slots = tuple(slot(a, t) for a, t in pattern.attrs)
    return BeliefPattern(
        pattern.name, ids, slots, pattern.negated, pattern.span, pattern_text(pattern)
    )


def slot(attr: str, term: syn.Term) -> Slot:
    """The slot for `term` at `attr`: a variable to bind or a constant to test."""
    match term:
        case syn.Var(name=name):
            return Slot(attr, var=name)
        case syn.Num(value=value):
            return Slot(attr, const=value)
        case syn.Sym(name=name):
            return Slot(attr, const=name)


@record
class _Unit:
    """What compiling one rule needs: the functions, parameters, concept names."""

    library: FunctionLibrary
    parameters: Mapping[str, Value]
    concepts: frozenset[str]

    def expr(self, expr: syn.Expr, label: str) -> Evaluator:
        return compile_expr(expr, self.library, self.parameters, label)

    def entity(self, pattern: syn.Pattern) -> EntityPattern:
        ident = slot("id", pattern.ids[0]) if pattern.ids else Slot("id")
        slots = tuple(slot(a, t) for a, t in pattern.attrs)
        return EntityPattern(pattern.name, ident, slots, pattern.span)

    def belief(self, pattern: syn.Pattern) -> BeliefPattern:
        return belief_pattern(pattern)

    def condition(self, pattern: syn.Pattern) -> Condition:
        if pattern.name in self.concepts or pattern.negated:
            return self.belief(pattern)
        return self.entity(pattern)

    def rule(self, label: str, order: int, form: _RuleForm) -> Rule:
        elements = tuple(self.entity(p) for p in getattr(form, "elements", ()))
        conditions = tuple(self.condition(p) for p in form.conditions)
        binds = tuple((v, self.expr(e, f"{label} :binds ?{v}")) for v, e in form.binds)
        tests = tuple(self.expr(t, f"{label} :tests") for t in form.tests)
        return Rule(label, order, elements, conditions, binds, tests, form.span)

    def update(self, update: syn.Update, label: str) -> Update:
        values = tuple((a, self.expr(e, f"{label} ^{a}")) for a, e in update.values)
        spreads = tuple(
            (a, Spread(e.op, *(self.expr(x, f"{label} ^{a}") for x in e.args)))
            for a, e in update.values
            if isinstance(e, syn.Call) and e.op in DISTRIBUTIONS
        )
        return Update(update.kind, slot("id", update.ident), values, spreads)

    def concept(self, c: syn.ConceptDef, order: int) -> Concept:
        label = f"concept {c.name}"
        veracity = (
            None if c.veracity is None else self.expr(c.veracity, f"{label} :veracity")
        )
        head, rule = self.belief(c.head), self.rule(label, order, c)
        return Concept(c.name, head, rule, veracity, c)

    def skill(self, s: syn.SkillDef, order: int) -> Skill:
        label = f"skill {s.name}"
        control = tuple(self.update(u, f"{label} :control") for u in s.control)
        integral = tuple(self.update(u, f"{label} :integral") for u in s.integral)
        derivative = tuple(self.update(u, f"{label} :derivative") for u in s.derivative)
        params = tuple(p.name for p in s.params)
        rule, target = self.rule(label, order, s), self.belief(s.target)
        return Skill(s.name, params, rule, control, target, s, integral, derivative)

    def motive(self, m: syn.MotiveDef, order: int) -> Motive:
        label = f"motive {m.name}"
        function = self.expr(m.function, f"{label} :function")
        head, rule = self.belief(m.head), self.rule(label, order, m)
        return Motive(m.name, head, rule, function, m.kind, m)

    def process(self, p: syn.ProcessDef, order: int) -> Process:
        label = f"process {p.name}"
        changes = tuple(self.update(u, f"{label} :changes") for u in p.changes)
        rule = self.rule(label, order, p)
        params = tuple(v.name for v in p.params)
        return Process(p.name, params, rule, changes, p)


_RuleForm = syn.ConceptDef | syn.SkillDef | syn.MotiveDef | syn.ProcessDef
