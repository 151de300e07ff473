"""Python source text for checked expressions: the code generator of the compiler.

The text is written from the syntax tree alone, never from what the user
typed, and every identifier in it is one this module makes up:

- ``_env`` and ``_mismatch``, the arguments of a rule's evaluator; a rule's
  ``?x`` becomes ``_env['x']``, its key written with `repr`;
- ``_a0, _a1, ...`` (parameters) and ``_l0, _l1, ...`` (``:binds``) inside a
  user function, which is itself ``_f0, _f1, ...``;
- ``_b0, _b1, ...`` for the implementations of CALL builtins, by table index.

Numbers are written with ``repr(float)`` (only finite ones, checked before),
symbols with ``repr(str)``, parameters as the constants they are, and
operators only from the builtins table. There is no attribute access. Every
fragment is a Python primary (a name, literal, call, subscript or a
parenthesised expression), so fragments combine without precedence surprises.

Arithmetic starts from the operator's identity (``-0.0 + a + b``,
``1.0 * a``), which leaves every float unchanged but makes a symbol operand
a ``TypeError`` even when it is the only one, so strings are never
concatenated or repeated, and folds an int operand from a float as the
interpreter does. When the first operand is surely a float (a literal, a
comparison, a math function's value: `SourceWriter.surely_float`) the chain
does all that without it and is written without it. Comparisons and ``not``
yield 1.0 or 0.0; in a test position
(``cond``, ``if``, operands of ``and``/``or`` there) they stay Python booleans.
"""

from __future__ import annotations

import hashlib
import linecache
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from pugu.errors import PugResourceError
from pugu.expr.builtins import BUILTINS, Builtin, Emit
from pugu.expr.validate import parameter_value
from pugu.lang.span import Span
from pugu.lang.syntax import (
    MISMATCH,
    Call,
    Cond,
    Expr,
    If,
    Num,
    Special,
    Sym,
    Value,
    Var,
)

BUILTIN_NAMES: dict[str, str] = {name: f"_b{i}" for i, name in enumerate(BUILTINS)}
"""The generated name of each builtin's implementation."""

_OPERATORS = frozenset({"+", "-", "*", "/", "<", ">", "<=", ">=", "==", "!="})
_IDENTITIES = {"+": "-0.0", "*": "1.0"}
_FLOATS = frozenset(
    {"+", "*", "/", "<", ">", "<=", ">=", "=", "/=", "not", "sign", "floor"}
    | {"sqrt", "sin", "cos", "tan", "asin", "acos", "atan2", "degrees", "radians"}
    | {"exp", "log"}
)
"""Builtins whose value is a float for any numbers given (``+`` and ``*`` as
written here: from a float), or 1.0/0.0."""


def number(value: float) -> str:
    """A finite float as a Python primary: ``2.5``, ``(-1.0)``."""
    if not math.isfinite(value):
        raise ValueError(f"cannot emit the non-finite number {value!r}")
    # float.__repr__ and str.__repr__ (not repr) so that no subclass of a
    # record's value can choose its own text.
    text = float.__repr__(float(value))
    return f"({text})" if text.startswith("-") else text


def constant(value: object) -> str:
    """A symbol as a string literal, anything else as a finite float."""
    if isinstance(value, str):
        return str.__repr__(value)
    return number(float(value))  # type: ignore[arg-type]


@dataclass(slots=True)
class SourceWriter:
    """Writes checked expressions as Python expressions.

    `variables` maps ``?variables`` to local names, or is None for a rule's
    expression, whose variables are looked up in ``_env``. `functions` maps
    user functions to their generated names, and `floats` names those whose
    value is surely a float (`pugu.expr.library.FunctionLibrary.floats`).
    `namespace` collects the builtin implementations the text refers to;
    `called` the user functions.
    """

    functions: Mapping[str, str]
    params: Mapping[str, Value]
    variables: Mapping[str, str] | None = None
    namespace: dict[str, object] = field(default_factory=dict)
    called: list[str] = field(default_factory=list)
    floats: frozenset[str] = frozenset()

    def value(self, expr: Expr) -> str:
        """The Python expression computing `expr`'s value."""
        match expr:
            case Num():
                return number(expr.value)
            case Sym():
                return constant(expr.name)
            case Var():
                if self.variables is None:
                    return f"_env[{constant(expr.name)}]"
                return self.variables[expr.name]
            case Special():
                if expr.name == MISMATCH:
                    return "_mismatch"
                return constant(parameter_value(expr, self.params, "", True))
            case Call():
                return self._call(expr, test=False)
            case Cond():
                return self._cond(expr)
            case If():
                then, orelse = self.value(expr.then), self.value(expr.orelse)
                return f"({then} if {self.test(expr.test)} else {orelse})"
        raise TypeError(f"not an expression: {expr!r}")

    def test(self, expr: Expr) -> str:
        """A Python expression with `expr`'s truth value (maybe a bool)."""
        if isinstance(expr, Call) and expr.op in BUILTINS:
            return self._call(expr, test=True)
        return self.value(expr)

    def _cond(self, cond: Cond) -> str:
        default = "0.0" if cond.default is None else self.value(cond.default)
        if not cond.clauses:
            return default
        branches = [
            f"{self.value(value)} if {self.test(test)} else"
            for test, value in cond.clauses
        ]
        return f"({' '.join(branches)} {default})"

    def _call(self, call: Call, *, test: bool) -> str:
        builtin = BUILTINS.get(call.op)
        if builtin is None:
            name = self.functions[call.op]
            self.called.append(call.op)
            return f"{name}({', '.join(self.value(arg) for arg in call.args)})"
        if builtin.emit is Emit.LOGIC:
            return self._logic(builtin, call.args, test=test)
        args = [self.value(arg) for arg in call.args]
        if builtin.emit is Emit.CALL:
            name = BUILTIN_NAMES[builtin.name]
            if builtin.of_float is not None:  # no Python-level call
                self.namespace[name], self.namespace["_float"] = builtin.of_float, float
                return f"_float({name}({', '.join(args)}))"
            self.namespace[name] = builtin.impl
            return f"{name}({', '.join(args)})"
        op = _operator(builtin)
        if builtin.emit is Emit.COMPARE:
            compare = f"({args[0]} {op} {args[1]})"
            return compare if test else f"(1.0 if {compare} else 0.0)"
        if builtin.emit is Emit.NEGATE and len(args) == 1:
            return f"(-{args[0]})"
        if op in _IDENTITIES and not self.surely_float(call.args[0]):
            args.insert(0, _IDENTITIES[op])
        return "(" + f" {op} ".join(args) + ")"

    def surely_float(self, expr: Expr) -> bool:
        """Whether `expr`'s value is a float (or an error) whatever its inputs.

        A chain whose first operand is one needs no identity: the identity
        leaves a float as it is, and each later operation is then a float's,
        which raises on a symbol. A difference with a float operand is a
        float (an int minus a float is one), ``abs``, ``min`` and ``max`` of
        floats are floats, and so is a user function in `floats`. Variables
        may hold an int or a symbol (ints come from the Python API), so they
        do not count.
        """
        match expr:
            case Num():
                return True
            case Special():
                if expr.name == MISMATCH:
                    return True
                found = parameter_value(expr, self.params, "", True)
                return not isinstance(found, str)
            case Call():
                return self._float_call(expr)
            case If():
                return self.surely_float(expr.then) and self.surely_float(expr.orelse)
            case Cond():
                values = [value for _, value in expr.clauses]
                if expr.default is not None:
                    values.append(expr.default)
                return all(self.surely_float(value) for value in values)
        return False

    def _float_call(self, call: Call) -> bool:
        """`surely_float` for a call."""
        if call.op in _FLOATS or call.op in self.floats:
            return True
        if call.op == "-":  # a float anywhere in a difference makes it one
            return any(self.surely_float(arg) for arg in call.args)
        if call.op in ("abs", "min", "max"):
            return all(self.surely_float(arg) for arg in call.args)
        return False

    def _logic(self, builtin: Builtin, args: tuple[Expr, ...], *, test: bool) -> str:
        emit = self.test if test else self.value
        if builtin.name == "not":
            operand = self.test(args[0])
            return f"(not {operand})" if test else f"(0.0 if {operand} else 1.0)"
        op = "and" if builtin.name == "and" else "or"
        return "(" + f" {op} ".join(emit(arg) for arg in args) + ")"


def _operator(builtin: Builtin) -> str:
    if builtin.python not in _OPERATORS:
        raise ValueError(f"builtin {builtin.name} has no safe Python operator")
    return builtin.python


def define(
    source: str, namespace: Mapping[str, object], label: str, span: Span
) -> dict[str, Any]:
    """Run generated `source` with no Python builtins; return the names it defines.

    The globals hold only `namespace` (generated names of builtin
    implementations and user functions) and an empty ``__builtins__``. The
    source is registered with `linecache` under its file name, ``<pugu
    LABEL HASH>`` (the hash of the source), so that tracebacks, pdb and
    `inspect.getsource` show the generated lines.

    Raises:
        PugResourceError: if CPython cannot compile the text because it is
            too large or too deeply nested.
    """
    scope: dict[str, Any] = {"__builtins__": {}, **namespace}
    digest = hashlib.sha256(source.encode()).hexdigest()[:12]
    filename = f"<pugu {label} {digest}>"
    try:
        code = compile(source, filename, "exec", dont_inherit=True)
    except (SyntaxError, RecursionError, MemoryError) as exc:
        detail = str(exc).replace(filename, f"<pugu {label}>")  # no hash in messages
        raise PugResourceError(
            f"in {label}: expression too large for the compiler ({detail})", span
        ) from None
    lines = source.splitlines(keepends=True)
    linecache.cache[filename] = (len(source), None, lines, filename)
    exec(code, scope)
    return {
        name: value
        for name, value in scope.items()
        if name != "__builtins__" and name not in namespace
    }
