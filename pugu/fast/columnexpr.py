"""Checked expressions as numpy text over columns: one value per entity of a type.

`pugu.fast.columnrules` evaluates a rule for every entity of a wide type at
once (issue 17): the variables its last pattern binds are float columns
(numpy arrays, one value per entity, in row order), the others Python
values. `ArrayWriter` writes an expression over them as numpy operations
that give each entity the value the scalar text (`pugu.expr.codegen`)
gives it, to the bit:

- ``+ - * /``, comparisons, ``abs`` and ``sqrt`` are IEEE operations that
  numpy and Python round alike; the text keeps the scalar text's operands
  and order (identities included);
- ``min``, ``max``, ``sign``, ``floor``, ``cond``, ``if`` and comparisons
  used as values are written with ``_where`` so that ties, signed zeros
  and NaNs come out as Python's (``min(a, b)`` is ``b if b < a else a``;
  ``float(math.floor(-0.0))`` is ``0.0``);
- the other math functions (``sin``, ``atan2``, ...) are numpy's where
  they give Python's values on this installation, and otherwise Python's
  own ``math`` function on each value
  (`pugu.fast.columns.math_functions`).

A value is computed only for the entities the scalar path computes it for
(a branch of a ``cond`` for those that take it, and so on), under
``numpy.errstate`` raising on overflow, invalid operations and division
by zero: an error raises where the scalar path raises one or computes a
value that is not finite (which it declines), and the fast tier declines;
the scalar path then decides, as it always has. A value is therefore
finite wherever no error was raised. What the writer does not take
(symbols, ``and``/``or`` as values, ``$MISMATCH``) raises `NotColumnar`,
and the loop over that type is not made.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from pugu.expr.builtins import BUILTINS, Builtin, Emit
from pugu.expr.codegen import SourceWriter, number
from pugu.kb.check_index import walk
from pugu.lang.syntax import Call, Cond, Expr, If, Num, Special, Sym, Value, Var

_EACH = frozenset({"sin", "cos", "tan", "asin", "acos", "atan2", "exp", "log"})
"""Math functions run by Python's ``math`` on each value (`_each`)."""

_SCALED = {"degrees": "_DEG", "radians": "_RAD"}
"""Conversions written as CPython writes them: one multiplication by a constant."""


class NotColumnar(Exception):
    """An expression or rule the column writers do not take."""


@dataclass(slots=True)
class ArrayWriter:
    """Writes an expression whose `arrays` variables are columns as numpy text.

    `variables` maps every ``?variable`` to its local; `scalar` writes the
    parts that read no column (`pugu.expr.codegen.SourceWriter`), which
    are then Python values as on the scalar path. Text is written for the
    entities of an index (the text of a local: None for all, or an array of
    row numbers), and gives one value per entity of it: a branch of a
    ``cond`` or ``if``, and the operands of ``and`` and ``or`` after the
    first, are computed only for the entities the scalar path computes them
    for (``_choose``, ``_both``, ``_either``), so that an error is raised
    exactly where the scalar path would raise one.
    """

    scalar: SourceWriter
    variables: Mapping[str, str]
    arrays: frozenset[str]
    count: int = 0

    def columnar(self, expr: Expr) -> bool:
        """Whether `expr` reads a column."""
        return any(isinstance(n, Var) and n.name in self.arrays for n in walk(expr))

    def value(self, expr: Expr, index: str) -> str:
        """Numpy text of `expr`'s value for each entity of `index` (or a scalar's)."""
        if not self.columnar(expr):
            if isinstance(expr, (Sym, Special)) and not _numeric(expr, self.scalar):
                raise NotColumnar("a symbol beside a column")
            return self.scalar.value(expr)
        match expr:
            case Var():
                local = self.variables[expr.name]
                return local if index == "None" else f"_at({local}, {index})"
            case Call():
                return self._call(expr, index)
            case Cond():
                return self._cond(list(expr.clauses), expr.default, index)
            case If():
                return self._cond([(expr.test, expr.then)], expr.orelse, index)
        raise NotColumnar(f"not an expression over columns: {expr!r}")

    def test(self, expr: Expr, index: str) -> str:
        """Numpy text of `expr`'s truth for each entity of `index` (or a scalar's)."""
        if not self.columnar(expr):
            return f"_truth({self.scalar.test(expr)})"
        if isinstance(expr, Call) and expr.op in BUILTINS:
            builtin = BUILTINS[expr.op]
            if builtin.emit is Emit.COMPARE:
                return self._compare(builtin, expr, index)
            if builtin.emit is Emit.LOGIC:
                return self._logic(builtin, expr, index)
        return f"({self.value(expr, index)} != 0.0)"

    def _fresh(self) -> str:
        self.count += 1
        return f"_x{self.count}"

    def _cond(
        self, clauses: list[tuple[Expr, Expr]], default: Expr | None, index: str
    ) -> str:
        if not clauses:
            return "0.0" if default is None else self.value(default, index)
        (test, value), rest = clauses[0], clauses[1:]
        parts = [value, *(e for clause in rest for e in clause)]
        if default is not None:
            parts.append(default)
        if all(map(_total, parts)):
            then = self.value(value, index)
            orelse = self._cond(rest, default, index)
            return f"_where({self.test(test, index)}, {then}, {orelse})"
        inner = self._fresh()
        then = self.value(value, inner)
        orelse = self._cond(rest, default, inner)
        return (
            f"_choose({self.test(test, index)}, {index}, "
            f"lambda {inner}: {then}, lambda {inner}: {orelse})"
        )

    def _call(self, call: Call, index: str) -> str:
        builtin = BUILTINS.get(call.op)
        if builtin is None:
            raise NotColumnar(f"user function {call.op} not inlined")
        if builtin.emit is Emit.COMPARE:
            return f"_where({self._compare(builtin, call, index)}, 1.0, 0.0)"
        if builtin.emit is Emit.LOGIC:
            if builtin.name != "not":
                raise NotColumnar(f"{builtin.name} as a value")
            return f"_where({self.test(call.args[0], index)}, 0.0, 1.0)"
        args = [self.value(arg, index) for arg in call.args]
        if builtin.emit is Emit.CALL:
            return self._function(builtin, args)
        if builtin.emit is Emit.NEGATE and len(args) == 1:
            return f"(-{args[0]})"
        op = builtin.python
        if op in ("+", "*") and not self.scalar.surely_float(call.args[0]):
            args.insert(0, "-0.0" if op == "+" else "1.0")
        return "(" + f" {op} ".join(args) + ")"

    def _function(self, builtin: Builtin, args: list[str]) -> str:
        name = builtin.name
        if name in _EACH:
            return f"_math_{name}({', '.join(args)})"
        if name in _SCALED:
            return f"({args[0]} * {_SCALED[name]})"
        if name in ("min", "max"):
            op = "<" if name == "min" else ">"
            text = args[0]
            for arg in args[1:]:
                text = f"_where({arg} {op} {text}, {arg}, {text})"
            return text
        if name == "abs":
            return f"_cabs({args[0]})"
        if name == "sqrt":
            return f"_csqrt({args[0]})"
        if name == "sign":
            x = args[0]
            return f"_where({x} > 0.0, 1.0, _where({x} < 0.0, -1.0, 0.0))"
        if name == "floor":
            return f"(_cfloor({args[0]}) + 0.0)"  # float(math.floor(-0.0)) is 0.0
        raise NotColumnar(f"no column form of {name}")

    def _compare(self, builtin: Builtin, call: Call, index: str) -> str:
        left, right = (self.value(arg, index) for arg in call.args)
        return f"({left} {builtin.python} {right})"

    def _logic(self, builtin: Builtin, call: Call, index: str) -> str:
        if builtin.name == "not":
            return f"(~{self.test(call.args[0], index)})"
        join = "_both" if builtin.name == "and" else "_either"
        first, *rest = call.args
        text = self.test(first, index)
        for arg in rest:
            inner = self._fresh()
            text = f"{join}({text}, {index}, lambda {inner}: {self.test(arg, inner)})"
        return text


_TOTAL = frozenset(
    {"+", "-", "*", "<", ">", "<=", ">=", "=", "/=", "not", "abs", "min", "max"}
    | {"sign", "floor", "sin", "cos", "atan2", "degrees", "radians"}
)
"""Operations that fail on no finite number (an overflow aside)."""


def _total(expr: Expr) -> bool:
    """Whether `expr` fails for no finite inputs, but by overflowing.

    The branches of such a ``cond`` are computed for every entity and
    chosen from (``_where``): an overflow in a branch not taken raises, and
    the fast tier declines where the scalar path would not have to, which
    costs time and changes no result. Other branches (a division by a
    variable, ``sqrt``, ``asin``, ``log``, ...) are computed only for the
    entities that take them (``_choose``).
    """
    return all(_fails_for_no_number(node) for node in walk(expr))


def _fails_for_no_number(node: Expr) -> bool:
    """Whether one node's own operation fails for no finite number."""
    if not isinstance(node, Call):
        return True  # a leaf, or a cond/if, whose parts `walk` visits
    if node.op == "/":
        return all(isinstance(d, Num) and d.value != 0.0 for d in node.args[1:])
    return node.op in _TOTAL


def _numeric(expr: Sym | Special, scalar: SourceWriter) -> bool:
    """Whether a symbol-like leaf is in fact a number (a numeric parameter)."""
    return isinstance(expr, Special) and scalar.surely_float(expr)


def float_text(value: Value) -> str:
    """A constant as the text a column expression compares with."""
    if isinstance(value, str):
        raise NotColumnar("a symbol beside a column")
    return number(float(value))
