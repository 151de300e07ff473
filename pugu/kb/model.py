"""Long-term knowledge in runtime form: rules with compiled expressions.

Each record is frozen. Patterns are turned into `EntityPattern` (matches a
percept) and `BeliefPattern` (matches a belief) with their slots split into
constants to filter on and variables to bind, so matching never inspects
syntax. Every expression is an `Evaluator` compiled once at load time. Each
concept, skill, motive and process keeps the syntax it was compiled from
(`form`): the fast tier (`pugu.fast`) writes its generated code from it when
first asked, and the reference engines never read it.
"""

from __future__ import annotations

from dataclasses import field

from pugu.expr.compile import Evaluator
from pugu.lang import syntax as syn
from pugu.lang.span import Span
from pugu.lang.syntax import MotiveKind, Value
from pugu.records import record


@record
class Slot:
    """One pattern position: an attribute bound to a variable or fixed to a constant.

    Exactly one of `var` and `const` is set (`var` is the name without ``?``).
    """

    attr: str
    var: str | None = None
    const: Value | None = None


@record
class EntityPattern:
    """Matches a percept of type `kind` whose ``^id`` fits `ident`."""

    kind: str
    ident: Slot
    slots: tuple[Slot, ...]
    span: Span = field(compare=False, repr=False)


@record
class BeliefPattern:
    """Matches a belief of `predicate` whose ids fit `ids`; may be negated."""

    predicate: str
    ids: tuple[Slot, ...]
    slots: tuple[Slot, ...]
    negated: bool
    span: Span = field(compare=False, repr=False)
    text: str = ""  # the pattern as written, for messages and traces


Condition = EntityPattern | BeliefPattern


@record
class Rule:
    """The matching part shared by concepts, skills, motives and processes."""

    label: str
    order: int
    elements: tuple[EntityPattern, ...]
    conditions: tuple[Condition, ...]
    binds: tuple[tuple[str, Evaluator], ...]
    tests: tuple[Evaluator, ...]
    span: Span = field(compare=False, repr=False)


@record
class Spread:
    """A distribution written as an attribute's whole value: its two parameters.

    `kind` is ``gaussian`` (`first` the mean, `second` the standard
    deviation) or ``uniform`` (`first` the low, `second` the high bound).
    The attribute's evaluator gives the nominal value; a sampled simulation
    evaluates these two and draws (`pugu.sampling`).
    """

    kind: str
    first: Evaluator
    second: Evaluator


@record
class Update:
    """New values for one entity's attributes (a control or a change)."""

    kind: str
    ident: Slot
    values: tuple[tuple[str, Evaluator], ...]
    spreads: tuple[tuple[str, Spread], ...] = ()
    """The attributes whose value is a distribution, with its parameters."""


@record
class Concept:
    """A conceptual rule: infers `head` beliefs with a graded veracity."""

    name: str
    head: BeliefPattern
    rule: Rule
    veracity: Evaluator | None  # None: crisp, veracity 1
    form: syn.ConceptDef = field(compare=False, repr=False)


@record
class Skill:
    """A skill: control equations driven by the mismatch of its target."""

    name: str
    params: tuple[str, ...]
    rule: Rule
    control: tuple[Update, ...]
    target: BeliefPattern
    form: syn.SkillDef = field(compare=False, repr=False)
    integral: tuple[Update, ...] = ()
    """Integral gains (``:integral``) beside the proportional `control`."""
    derivative: tuple[Update, ...] = ()
    """Derivative gains (``:derivative``) beside the proportional `control`."""

    @property
    def pid(self) -> bool:
        """Whether the skill gives integral or derivative gains (PID control)."""
        return bool(self.integral or self.derivative)


@record
class Motive:
    """A motive: the utility of its head belief when its conditions match."""

    name: str
    head: BeliefPattern
    rule: Rule
    function: Evaluator
    kind: MotiveKind
    form: syn.MotiveDef = field(compare=False, repr=False)


@record
class Process:
    """A process: summed changes to entity attributes on every cycle."""

    name: str
    params: tuple[str, ...]
    rule: Rule
    changes: tuple[Update, ...]
    form: syn.ProcessDef = field(compare=False, repr=False)
