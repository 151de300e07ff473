"""The surface syntax tree: frozen records for every form of the language.

The builder (`pugu.lang.build`) produces these from s-expressions and the
printer (`pugu.lang.printer`) turns them back into canonical text. Spans are
kept on every record for messages but are excluded from equality, and so are
comments, which only the printer reads.

Expressions (`Expr`) are immutable trees of numbers, symbols, ``?variables``,
``$specials`` (``$MISMATCH`` and named parameters), calls, ``cond`` and
``if``. Patterns (`Pattern`) describe a percept or a belief: a type or
predicate name, the ``^id`` value (one term, or a tuple of terms for a
relation), and ``^attribute`` terms.
"""

from __future__ import annotations

from dataclasses import field
from enum import StrEnum

from pugu.lang.span import Span
from pugu.records import record

Value = float | str
"""A value in a percept, a belief or an expression: a number or a symbol."""

MISMATCH = "MISMATCH"
"""The name of the special ``$MISMATCH`` (one minus the target's veracity)."""


@record
class Num:
    """A number literal."""

    value: float
    span: Span = field(compare=False, repr=False)


@record
class Sym:
    """A symbol constant, such as ``target`` in ``^type target``."""

    name: str
    span: Span = field(compare=False, repr=False)


@record
class Var:
    """A ``?variable``; `name` is without the question mark."""

    name: str
    span: Span = field(compare=False, repr=False)


@record
class Special:
    """``$MISMATCH`` or a named parameter such as ``$avoid-gain``."""

    name: str
    span: Span = field(compare=False, repr=False)


@record
class Call:
    """An operator or function applied to arguments: ``(+ ?a 1)``."""

    op: str
    args: tuple[Expr, ...]
    span: Span = field(compare=False, repr=False)


@record
class Cond:
    """``(cond (test value) ... (t value))``; `default` is the ``t`` clause."""

    clauses: tuple[tuple[Expr, Expr], ...]
    default: Expr | None
    span: Span = field(compare=False, repr=False)


@record
class If:
    """``(if test then else)``."""

    test: Expr
    then: Expr
    orelse: Expr
    span: Span = field(compare=False, repr=False)


Expr = Num | Sym | Var | Special | Call | Cond | If
Term = Num | Sym | Var
"""What may stand in a pattern slot: a constant or a variable."""


@record
class Pattern:
    """A percept or belief pattern: ``(object ^id ?o ^angle ?a)``.

    `ids` holds one term for a percept (``^id ?o``) or a relation written with
    one id, and several for a relation written ``^id (?r ?o)``; `relation`
    records which way it was written so the printer can restore it.
    `negated` is true for ``(not PATTERN)``.
    """

    name: str
    ids: tuple[Term, ...]
    attrs: tuple[tuple[str, Term], ...]
    span: Span = field(compare=False, repr=False)
    negated: bool = False
    relation: bool = False


@record
class Update:
    """One entity's new values: a ``:control`` or ``:changes`` clause."""

    kind: str
    ident: Term
    values: tuple[tuple[str, Expr], ...]
    span: Span = field(compare=False, repr=False)


Binds = tuple[tuple[str, Expr], ...]


@record(kw_only=True)
class ConceptDef:
    """A conceptual rule (paper 3.1): a graded relation over percepts."""

    head: Pattern
    elements: tuple[Pattern, ...] = ()
    conditions: tuple[Pattern, ...] = ()
    binds: Binds = ()
    tests: tuple[Expr, ...] = ()
    veracity: Expr | None = None
    span: Span = field(compare=False, repr=False)

    @property
    def name(self) -> str:
        """The concept's predicate."""
        return self.head.name


@record(kw_only=True)
class SkillDef:
    """A skill (paper 3.1): control equations driven by a target's mismatch."""

    name: str
    params: tuple[Var, ...]
    elements: tuple[Pattern, ...] = ()
    conditions: tuple[Pattern, ...] = ()
    binds: Binds = ()
    tests: tuple[Expr, ...] = ()
    control: tuple[Update, ...] = ()
    target: Pattern
    span: Span = field(compare=False, repr=False)
    integral: tuple[Update, ...] = ()
    """Integral gains beside `control`, one value per controlled attribute."""
    derivative: tuple[Update, ...] = ()
    """Derivative gains beside `control`, one value per controlled attribute."""


class MotiveKind(StrEnum):
    """Whether a motive scores a belief once (achievement) or every cycle."""

    ACHIEVEMENT = "achievement"
    MAINTENANCE = "maintenance"


@record(kw_only=True)
class MotiveDef:
    """A motive (paper 3.1): the utility of a belief, as a function of a match."""

    head: Pattern
    conditions: tuple[Pattern, ...] = ()
    binds: Binds = ()
    tests: tuple[Expr, ...] = ()
    function: Expr
    kind: MotiveKind
    violation: bool | None = None
    """``:violation t`` or ``nil``; None when not written (see `is_constraint`)."""
    span: Span = field(compare=False, repr=False)

    @property
    def is_constraint(self) -> bool:
        """Whether a negative utility of this motive in a world is a violation.

        A maintenance motive is a constraint unless written ``:violation nil``;
        an achievement motive never is.
        """
        return self.kind is MotiveKind.MAINTENANCE and self.violation is not False

    @property
    def name(self) -> str:
        """The predicate of the belief this motive scores."""
        return self.head.name


@record(kw_only=True)
class ProcessDef:
    """A process (paper 3.1): summed changes to entity attributes each cycle."""

    name: str
    params: tuple[Var, ...]
    elements: tuple[Pattern, ...] = ()
    conditions: tuple[Pattern, ...] = ()
    binds: Binds = ()
    tests: tuple[Expr, ...] = ()
    changes: tuple[Update, ...] = ()
    span: Span = field(compare=False, repr=False)


@record(kw_only=True)
class FunctionDef:
    """A function written in the language itself, such as the rover's ``*dd``."""

    name: str
    params: tuple[Var, ...]
    binds: Binds = ()
    value: Expr
    span: Span = field(compare=False, repr=False)


@record(kw_only=True)
class ParameterDef:
    """A named numeric parameter with its default, used as ``$name``."""

    name: str
    value: Value
    span: Span = field(compare=False, repr=False)


@record(kw_only=True)
class PositionDef:
    """Which attributes of an entity type are its world-frame position.

    ``(drone ^x ^y)``, optionally ``(zone ^x ^y :radius ^radius)``: the
    pictures place every entity of `kind` at (`x`, `y`), to scale when a
    `radius` attribute is named (docs/language.md).
    """

    kind: str
    x: str
    y: str
    radius: str | None = None
    span: Span = field(compare=False, repr=False)


Definition = ConceptDef | SkillDef | MotiveDef | ProcessDef | FunctionDef | ParameterDef


class Section(StrEnum):
    """The top-level sections of a knowledge file, in canonical order."""

    PARAMETERS = "parameters"
    FUNCTIONS = "functions"
    CONCEPTS = "concepts"
    SKILLS = "skills"
    MOTIVES = "motives"
    PROCESSES = "processes"
    POSITIONS = "positions"


@record
class Percept:
    """A percept in a problem file: a typed entity with attribute values."""

    kind: str
    ident: str
    attrs: tuple[tuple[str, Value], ...]
    span: Span = field(compare=False, repr=False)


@record
class ControlSpec:
    """A control attribute of an entity type and its cap range ``(low high)``."""

    kind: str
    attr: str
    low: float
    high: float
    span: Span = field(compare=False, repr=False)


@record
class Setting:
    """A named setting or parameter override in a problem file."""

    name: str
    value: Value
    span: Span = field(compare=False, repr=False)


@record
class AttributeNumber:
    """A number for an attribute of an entity type: a noise or a tolerance."""

    kind: str
    attr: str
    value: float
    span: Span = field(compare=False, repr=False)


@record(kw_only=True)
class ScenarioDef:
    """A problem file: knowledge used, percepts, controls, goals and settings."""

    name: str
    knowledge: tuple[tuple[str, Span], ...] = ()
    percepts: tuple[Percept, ...] = ()
    controls: tuple[ControlSpec, ...] = ()
    goals: tuple[Pattern, ...] = ()
    settings: tuple[Setting, ...] = ()
    noise: tuple[AttributeNumber, ...] = ()
    """Standard deviations: actuation (relative) on a control, perception else."""
    tolerances: tuple[AttributeNumber, ...] = ()
    """Monitoring tolerances per attribute (the knowledge world)."""
    span: Span = field(compare=False, repr=False)


@record(kw_only=True)
class Module:
    """What one knowledge file defines, by section, in file order."""

    file: str
    parameters: tuple[ParameterDef, ...] = ()
    functions: tuple[FunctionDef, ...] = ()
    concepts: tuple[ConceptDef, ...] = ()
    skills: tuple[SkillDef, ...] = ()
    motives: tuple[MotiveDef, ...] = ()
    processes: tuple[ProcessDef, ...] = ()
    positions: tuple[PositionDef, ...] = ()
