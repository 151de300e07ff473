"""Long-term knowledge in runtime form: rules with compiled expressions.

Each record is frozen. Patterns are turned into `EntityPattern` (matches a
percept) and `BeliefPattern` (matches a belief) with their slots split into
constants to filter on and variables to bind, so matching never inspects
syntax. Every expression is an `Evaluator` compiled once at load time, and
each concept, skill, motive and process also carries its whole rule as one
generated function (`pugu.kb.rulegen`), or None where the reference matcher
`pugu.match.match_rule` is used.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from pugu.expr.compile import Evaluator
from pugu.lang.span import Span
from pugu.lang.syntax import MotiveKind, Value


@dataclass(frozen=True, slots=True)
class Slot:
    """One pattern position: an attribute bound to a variable or fixed to a constant.

    Exactly one of `var` and `const` is set (`var` is the name without ``?``).
    """

    attr: str
    var: str | None = None
    const: Value | None = None


@dataclass(frozen=True, slots=True)
class EntityPattern:
    """Matches a percept of type `kind` whose ``^id`` fits `ident`."""

    kind: str
    ident: Slot
    slots: tuple[Slot, ...]
    span: Span = field(compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class BeliefPattern:
    """Matches a belief of `predicate` whose ids fit `ids`; may be negated."""

    predicate: str
    ids: tuple[Slot, ...]
    slots: tuple[Slot, ...]
    negated: bool
    span: Span = field(compare=False, repr=False)
    text: str = ""  # the pattern as written, for messages and traces


Condition = EntityPattern | BeliefPattern

GeneratedRule = Callable[..., Any]
"""A whole rule as one generated function (see `pugu.kb.rulebody`)."""


@dataclass(frozen=True, slots=True)
class RuleText:
    """A generated rule's source, kept so that rules can be fused into one function.

    `lines` are its body, indented inside the function and starting with the
    block a failed match leaves (a one-pass loop, or an ``if`` on the rows
    it needs when no failure must leave it from outside its loops);
    `namespace` holds the generated names the lines use
    (`pugu.kb.ruletext.fuse`).
    """

    prologue: tuple[str, ...]
    lines: tuple[str, ...]
    namespace: Mapping[str, object]


@dataclass(frozen=True, slots=True)
class Rule:
    """The matching part shared by concepts, skills, motives and processes."""

    label: str
    order: int
    elements: tuple[EntityPattern, ...]
    conditions: tuple[Condition, ...]
    binds: tuple[tuple[str, Evaluator], ...]
    tests: tuple[Evaluator, ...]
    span: Span = field(compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Update:
    """New values for one entity's attributes (a control or a change)."""

    kind: str
    ident: Slot
    values: tuple[tuple[str, Evaluator], ...]


@dataclass(frozen=True, slots=True)
class Concept:
    """A conceptual rule: infers `head` beliefs with a graded veracity."""

    name: str
    head: BeliefPattern
    rule: Rule
    veracity: Evaluator | None  # None: crisp, veracity 1
    code: GeneratedRule | None = field(default=None, compare=False, repr=False)
    text: RuleText | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Skill:
    """A skill: control equations driven by the mismatch of its target."""

    name: str
    params: tuple[str, ...]
    rule: Rule
    control: tuple[Update, ...]
    target: BeliefPattern
    code: GeneratedRule | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Motive:
    """A motive: the utility of its head belief when its conditions match."""

    name: str
    head: BeliefPattern
    rule: Rule
    function: Evaluator
    kind: MotiveKind
    code: GeneratedRule | None = field(default=None, compare=False, repr=False)
    text: RuleText | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True, slots=True)
class Process:
    """A process: summed changes to entity attributes on every cycle."""

    name: str
    params: tuple[str, ...]
    rule: Rule
    changes: tuple[Update, ...]
    code: GeneratedRule | None = field(default=None, compare=False, repr=False)
    text: RuleText | None = field(default=None, compare=False, repr=False)
