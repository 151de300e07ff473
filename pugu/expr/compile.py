"""The expression compiler: a checked syntax tree to a Python function, once.

`compile_expr` checks an expression (`pugu.expr.validate`), writes it as
Python source (`pugu.expr.codegen`, which only emits names it makes up),
compiles that text once in a namespace with an empty ``__builtins__``, and
wraps the result in an evaluator ``evaluator(env, mismatch)``. ``$MISMATCH``
is the explicit `mismatch` argument (0.0 where a rule has none), named
parameters are constants fixed at compile time, and user functions are the
compiled functions of a `FunctionLibrary`.

The fast path carries no bookkeeping. When the generated code raises, the
evaluation is replayed in the reference interpreter (`pugu.expr.interpret`),
which names the failing operation, so both report the same
`PugEvaluationError`. A NaN or an infinity never leaves an evaluator.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import cast

from pugu.errors import PugError, PugEvaluationError
from pugu.expr.codegen import SourceWriter, define
from pugu.expr.failure import evaluation_error, finish
from pugu.expr.library import FunctionLibrary
from pugu.expr.validate import Scope, check_expr
from pugu.lang.syntax import Expr, Value

Evaluator = Callable[[Mapping[str, Value], float], Value]
"""``evaluator(env, mismatch)``: `env` maps variable names (without ``?``) to
values; `mismatch` is the value of ``$MISMATCH`` (0.0 where unused)."""


def compile_expr(
    expr: Expr,
    library: FunctionLibrary,
    params: Mapping[str, Value],
    label: str,
) -> Evaluator:
    """Compile `expr` into an evaluator; `label` names the rule in messages.

    The evaluator returns a finite float or a symbol; comparisons yield 1.0
    or 0.0, and a ``cond`` with no true clause and no ``t`` clause yields 0.0.

    Raises:
        PugDefinitionError: at the offending span, for an unknown function or
            parameter, or a call with the wrong number of arguments.
        PugResourceError: if the expression is nested too deeply.
    """
    source, namespace = expression_source(expr, library, params, label)

    def explain(
        exc: Exception, env: Mapping[str, Value], mismatch: float
    ) -> PugEvaluationError:
        return _explain(exc, expr, env, mismatch, library, params, label)

    def check(value: object, env: Mapping[str, Value]) -> Value:
        return finish(value, label, env, expr.span)

    namespace |= {
        "_E": Exception,
        "_explain": explain,
        "_finish": check,
        "_type": type,
        "_float": float,
    }
    defined = define(source, namespace, label, expr.span)
    return cast(Evaluator, defined["_rule"])


def expression_source(
    expr: Expr,
    library: FunctionLibrary,
    params: Mapping[str, Value],
    label: str = "expression",
) -> tuple[str, dict[str, object]]:
    """Check `expr` and return its generated Python source and namespace.

    The source defines ``_rule(_env, _mismatch)``, the evaluator itself. The
    namespace maps the generated names of builtin implementations and user
    functions it calls to those; `compile_expr` adds the five runtime helpers
    the template names (``_E``, ``_explain``, ``_finish``, ``_type``,
    ``_float``). Exposed for inspection and for the escape tests.
    """
    check_expr(expr, Scope(label, library.arities, params))
    writer = SourceWriter(library.names, params, floats=library.floats)
    body = writer.value(expr)
    namespace = dict(writer.namespace)
    for name in writer.called:
        namespace[library.names[name]] = library.compiled[name]
    return _TEMPLATE.format(body=body), namespace


# The fast path: a finite float minus itself is exactly 0.0, NaN and the
# infinities are not; anything else (a symbol, a NaN) goes through `finish`.
# On an exception, the interpreter replays the evaluation to explain it.
_TEMPLATE = """\
def _rule(_env, _mismatch):
    try:
        _r = {body}
    except _E as _e:
        raise _explain(_e, _env, _mismatch) from _e
    if _type(_r) is _float and _r - _r == 0.0:
        return _r
    return _finish(_r, _env)
"""


def _explain(
    exc: Exception,
    expr: Expr,
    env: Mapping[str, Value],
    mismatch: float,
    library: FunctionLibrary,
    params: Mapping[str, Value],
    label: str,
) -> PugEvaluationError:
    """Replay a failed evaluation in the interpreter to name what failed.

    The interpreter is imported here, on the first failure: a run whose
    evaluations all succeed never loads it (start-up, issue 17).
    """
    from pugu.expr.interpret import evaluate

    try:
        evaluate(expr, env, mismatch, library.definitions, params, label=label)
    except PugEvaluationError as error:
        return error
    except (PugError, RecursionError):
        pass
    what = f"{type(exc).__name__}: {exc}"
    return evaluation_error(label, what, env, expr.span)
