"""Whole rules compiled to one generated Python function each (paper 3.1, 4.4).

`pugu.match.match_rule` interprets a rule: it walks its patterns, builds a
dictionary per partial match and calls one evaluator per expression. The
functions generated here do the same work as straight-line code: one nested
loop per pattern over the state's indexes, ``?variables`` as Python locals,
``:binds``, ``:tests`` and the rule's own expressions inlined (written by
`pugu.fast.ruleexpr` through `pugu.expr.codegen`), then the rule's body (a
belief, a utility, changes or controls, `pugu.fast.rulebody`). Matching
order, evaluation order and float arithmetic are those of the reference
path, so results are identical.

Safety follows `pugu.expr.compile`: the source is written from the checked
records alone, every identifier in it is generated here or by the
expression code generator, every name or value from a knowledge file is a
literal written with ``str.__repr__``/``float.__repr__``, there is no
attribute access (indexes arrive as bound ``get`` methods and accessors in
the namespace), and the code runs with an empty ``__builtins__``.

Every generated function takes, first, the state's indexes:
``_Rget(kind, ())`` (percept rows ``(ident, table)`` of a type, sorted by
id), ``_Iget((kind, ident))`` (one percept's attribute table),
``_Tget(predicate, _NOB)`` (a predicate's beliefs, ids to row, sorted by
ids: `pugu.mind.state.Beliefs.tables`) and the satisfaction threshold
``_th``. The generated code never reports errors itself: an evaluation
that fails or gives a value the reference would reject raises (a fault or
`pugu.fast.decline.Decline`), the fast tier declines, and the door runs
the reference, which raises the located `PugEvaluationError` it always
has.

Entry point: `RuleSource` (used by `pugu.fast.rulebody`); what the generated
code calls at run time is in `pugu.fast.ruleruntime`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from pugu.expr.codegen import constant
from pugu.expr.library import FunctionLibrary
from pugu.fast.kinds import Generated, RuleText
from pugu.fast.ruleexpr import Expressions
from pugu.fast.ruleruntime import HELPERS
from pugu.fast.ruletext import fuse, fuse_bound
from pugu.kb.model import (
    BeliefPattern,
    Condition,
    EntityPattern,
    Slot,
)
from pugu.lang.span import Span
from pugu.lang.syntax import Value
from pugu.mind.semantics import HELD, NEGATED, SATISFIED

INDEX_ARGS = "_Rget, _Iget, _Tget, _th"
"""The arguments every generated rule function starts with."""


def belief_lookup(predicate: str, ids: str) -> str:
    """Source text of the row of the belief ``(predicate, ids)``, or None.

    `predicate` and `ids` are source text (a literal or local, a tuple).
    """
    return f"_dget(_Tget({predicate}, _NOB), {ids})"


@dataclass(slots=True)
class RuleSource(Expressions):
    """Writes one generated rule function: matching, binds, tests, then a body.

    `variables` maps each bound ``?variable`` to its local; `texts` holds the
    variables known to hold symbols (entity ids), which ids may use as they
    are. `loops` counts the enclosing loops, the body's one-pass loop
    included: failing to match continues the innermost one.
    """

    library: FunctionLibrary
    params: Mapping[str, Value]
    on_fail: str
    prologue: tuple[str, ...] = ("_mismatch = 0.0",)
    lines: list[str] = field(default_factory=list)
    hoisted: list[str] = field(default_factory=list)  # run first: rows by type
    looped: list[str] = field(default_factory=list)  # the rows looped over, in order
    variables: dict[str, str] = field(default_factory=dict)
    texts: set[str] = field(default_factory=set)
    namespace: dict[str, object] = field(default_factory=lambda: dict(HELPERS))
    indent: int = 2
    loops: int = 1  # the one-pass loop around the body
    count: int = 0
    leaves: bool = False  # whether a failure outside every loop leaves the body
    fixed: tuple[str, ...] = ()  # locals fixed when the rule is bound, in order
    budget: bool = False  # whether it counts new beliefs (``_n``) against ``_maxb``
    constants: dict[str, str] = field(default_factory=dict)  # their tuples, named

    def fresh(self, prefix: str) -> str:
        """A new generated local name such as ``_v3``."""
        self.count += 1
        return f"{prefix}{self.count}"

    def emit(self, line: str) -> None:
        """Append `line` at the current indentation."""
        self.lines.append("    " * self.indent + line)

    def fail(self) -> str:
        """The statement that abandons the current partial match."""
        if self.indent == 2:  # outside every loop: it leaves the one-pass loop
            self.leaves = True
        return "continue"

    def rows_of(self, kind: str) -> str:
        """A local holding the percept rows of type `kind`, read once per call.

        Its name is the hexadecimal of the type's UTF-8 bytes, so that rules
        fused into one function share it.
        """
        local = f"_k{kind.encode().hex()}"
        line = f"{local} = _Rget({constant(kind)}, ())"
        if line not in self.hoisted:
            self.hoisted.append(line)
        return local

    def open_loop(self, header: str) -> None:
        """Start ``for ...:`` and indent its body.

        A rule with a `budget` checks it before each inner loop: a loop adds
        at most one belief per row, so the beliefs beyond the budget stay
        fewer than an inner loop's rows (the caller checks the end).
        """
        if self.budget and self.loops > 1:
            self.emit("if _n > _maxb: _replay()")
        self.emit(header)
        self.indent += 1
        self.loops += 1

    def bind_variable(self, name: str, local: str, *, text: bool) -> None:
        """Record that ``?name`` now lives in `local` (a symbol when `text`)."""
        self.variables[name] = local
        if text:
            self.texts.add(name)
        else:
            self.texts.discard(name)

    # ------------------------------------------------------------ patterns

    def patterns(self, patterns: tuple[Condition, ...]) -> bool:
        """Match every pattern in order; False when no match is ever possible."""
        for pattern in patterns:
            if isinstance(pattern, EntityPattern):
                possible = self._entity(pattern)
            else:
                possible = self._belief(pattern)
            if not possible:
                self.emit(self.fail())
                return False
        return True

    def _entity(self, pattern: EntityPattern) -> bool:
        ident, table = self.fresh("_p"), self.fresh("_t")
        slot = pattern.ident
        kind = constant(pattern.kind)
        if slot.var is not None and slot.var in self.variables:
            key = self.tuple_text([kind, self.variables[slot.var]])
            self.emit(f"{table} = _Iget({key})")
            self.emit(f"if {table} is None: {self.fail()}")
        elif slot.var is None and isinstance(slot.const, str):
            key = self.tuple_text([kind, constant(slot.const)])
            self.emit(f"{table} = _Iget({key})")
            self.emit(f"if {table} is None: {self.fail()}")
        elif slot.var is not None:
            rows = self.rows_of(pattern.kind)
            self.looped.append(rows)
            self.open_loop(f"for {ident}, {table} in {rows}:")
            self.bind_variable(slot.var, ident, text=True)
        else:
            return False  # no ^id, or a numeric one: never equals an id
        self._slots(pattern.slots, table)
        return True

    def _slots(self, slots: tuple[Slot, ...], table: str) -> None:
        """Bind or test each attribute slot against `table`.

        The slots that test a value known before the pattern (a constant, a
        variable bound earlier) come first, so that a row they reject is not
        read further: a missing attribute and a failed test both reject it,
        whatever the order. The others follow in order: each binds its
        variable, or tests it when a slot before it in the pattern bound it.
        """
        first: list[tuple[Slot, bool]] = []
        rest: list[tuple[Slot, bool]] = []
        bound: set[str] = set()  # bound by a slot before, in this pattern
        for slot in slots:
            if slot.var is None or slot.var in self.variables:
                first.append((slot, True))
            else:
                rest.append((slot, slot.var in bound))
                bound.add(slot.var)
        self._read(first, table)
        self._read(rest, table)

    def _read(self, slots: list[tuple[Slot, bool]], table: str) -> None:
        """Read `slots` from `table` in one ``try``: bind each, or test the tested."""
        if not slots:
            return
        checks: list[str] = []
        self.emit("try:")
        for slot, tested in slots:
            key = constant(slot.attr)
            if not tested:
                assert slot.var is not None
                local = self.fresh("_v")
                self.emit(f"    {local} = {table}[{key}]")
                self.bind_variable(slot.var, local, text=False)
                continue
            value = self.fresh("_w")
            self.emit(f"    {value} = {table}[{key}]")
            expected = (
                self.variables[slot.var]
                if slot.var is not None
                else constant(slot.const)
            )
            checks.append(f"{value} != {expected}")
        self.emit(f"except _KeyError: {self.fail()}")
        if checks:
            self.emit(f"if {' or '.join(checks)}: {self.fail()}")

    def _belief(self, pattern: BeliefPattern) -> bool:
        if pattern.negated:
            return self._negated(pattern)
        if any(s.var is None and not isinstance(s.const, str) for s in pattern.ids):
            return False  # a numeric id never equals a belief's (symbol) ids
        found = self.fresh("_q")
        if all(s.var is None or s.var in self.variables for s in pattern.ids):
            self.emit(f"{found} = {self.lookup(pattern)}")
            holds = _holds(f"_bver({found})")
            self.emit(f"if {found} is None or not {holds}: {self.fail()}")
            loose = [self.variables[s.var] for s in pattern.ids if s.var is not None]
            loose = [v for v in loose if v not in self._text_locals()]
            if loose:
                tests = " or ".join(f"_type({v}) is not _strt" for v in loose)
                self.emit(f"if {tests}: {self.fail()}")
        else:
            self._scan(pattern, found)
        table = self.fresh("_u")
        if pattern.slots:
            self.emit(f"{table} = _btab({found})")
            self._slots(pattern.slots, table)
        return True

    def _scan(self, pattern: BeliefPattern, found: str) -> None:
        """Loop over the beliefs of the pattern's predicate, binding its ids."""
        predicate = constant(pattern.predicate)
        self.open_loop(f"for {found} in _dvals(_Tget({predicate}, _NOB)):")
        ids = self.fresh("_w")
        self.emit(f"if not {_holds(f'_bver({found})')}: continue")
        self.emit(f"{ids} = _bids({found})")
        self.emit(f"if _len({ids}) != {len(pattern.ids)}: continue")
        for index, slot in enumerate(pattern.ids):
            item = f"{ids}[{index}]"
            if slot.var is None:
                self.emit(f"if {item} != {constant(slot.const)}: continue")
            elif slot.var in self.variables:
                self.emit(f"if {item} != {self.variables[slot.var]}: continue")
            else:
                local = self.fresh("_v")
                self.emit(f"{local} = {item}")
                self.bind_variable(slot.var, local, text=True)

    def _negated(self, pattern: BeliefPattern) -> bool:
        if any(s.var is not None and s.var not in self.variables for s in pattern.ids):
            return False  # an unbound id: the reference never matches it
        found, veracity = self.fresh("_q"), self.fresh("_w")
        self.emit(f"{found} = {self.lookup(pattern)}")
        self.emit(f"{veracity} = {HELD.format(row=found)}")
        self.emit(f"if not {_holds(NEGATED.format(veracity=veracity))}: {self.fail()}")
        return True

    def _text_locals(self) -> set[str]:
        return {self.variables[name] for name in self.texts}

    def ids(self, slots: tuple[Slot, ...]) -> str | None:
        """A tuple of bound ids as `pugu.match.ground_ids` makes it, or None."""
        parts: list[str] = []
        for slot in slots:
            if slot.var is None:
                parts.append(constant(str(slot.const)))
            elif slot.var not in self.variables:
                return None
            elif slot.var in self.texts:
                parts.append(self.variables[slot.var])
            else:
                parts.append(f"_str({self.variables[slot.var]})")
        return self.tuple_text(parts)

    def tuple_text(self, parts: list[str]) -> str:
        """The tuple of `parts` (source text), named once if the rule fixes them all.

        In a rule made to be bound (`define_bound`), a tuple of literals and
        fixed locals is made once when the rule is bound, not at every call.
        """
        text = "(" + "".join(f"{p}, " for p in parts) + ")"
        if not self.fixed or not all(
            p in self.fixed or p.startswith(("'", '"')) for p in parts
        ):
            return text
        name = self.constants.get(text)
        if name is None:
            name = self.constants[text] = f"_c{len(self.constants)}"
        return name

    def lookup(self, pattern: BeliefPattern) -> str:
        """The row of the belief a pattern whose ids are all bound names, or None."""
        ids = self.ids(pattern.ids)
        assert ids is not None
        return belief_lookup(constant(pattern.predicate), ids)

    def rule_text(self) -> RuleText:
        """The body written so far, inside its one-pass loop, for `fuse`.

        When the rule loops over several types, it first leaves if an inner
        one has no rows: between its loops a rule only reads attributes and
        compares values, which cannot fail in any other way, so the outer
        loops would find nothing. A body that no failure leaves from outside
        its loops needs no one-pass loop: an ``if`` on those rows does.
        """
        inner = self.looped[1:]
        if self.leaves:
            guard = (
                [f"        if not ({' and '.join(inner)}): continue"] if inner else []
            )
            head = "    for _once in _ONE:"
        else:
            guard, head = [], f"    if {' and '.join(inner) or 'True'}:"
        return RuleText(
            (*self.prologue, *self.hoisted),
            (head, *guard, *self.lines),
            MappingProxyType(dict(self.namespace)),
        )

    def define(self, header: str, label: str, span: Span) -> Generated:
        """Compile the written function with `header` as its arguments."""
        return fuse([((), self.rule_text())], header, self.on_fail, label, span)

    def define_bound(self, label: str, span: Span) -> Generated:
        """Compile ``_bind(FIXED) -> _rule(INDEX)``: the rule with `fixed` bound.

        `fixed` names the arguments of ``_bind``; the tuples made of them
        (`tuple_text`) are made once per binding.
        """
        constants = [f"{name} = {text}" for text, name in self.constants.items()]
        return fuse_bound(
            self.rule_text(),
            self.fixed,
            constants,
            INDEX_ARGS,
            self.on_fail,
            label,
            span,
        )


def _holds(veracity: str) -> str:
    """Whether `veracity` (text) is satisfied at the threshold ``_th``."""
    return SATISFIED.format(veracity=veracity, threshold="_th")
