"""Generated rule text compiled into a function, alone or several rules fused.

A generated rule (`pugu.kb.rulegen`) is kept as a `RuleText`: its body lines,
inside a one-pass loop that a failed match leaves, with the generated names
they use. `fuse` compiles one or more of them into one function; a rule
alone is the case of one.
"""

from __future__ import annotations

from collections.abc import Sequence

from pugu.expr.codegen import define
from pugu.kb.model import GeneratedRule, RuleText
from pugu.lang.span import Span


def fuse(
    parts: Sequence[tuple[tuple[str, ...], RuleText]],
    header: str,
    result: str,
    label: str,
    span: Span,
) -> GeneratedRule:
    """One function ``_rule(HEADER)`` running each rule's body in turn.

    Each part is the lines to run first (at the function's indentation) and
    the rule's text, which goes at the indentation of the last such line, or
    under it if it ends with ``:``; the function returns `result`. The
    rules' locals may share names: each body assigns every local it reads.
    Prologues are run once, in order, without repeats.
    """
    namespace: dict[str, object] = {}
    prologue: list[str] = []
    body: list[str] = []
    for before, text in parts:
        namespace.update(text.namespace)
        prologue.extend(line for line in text.prologue if line not in prologue)
        body.extend(f"    {line}" for line in before)
        extra = _indentation(before[-1]) if before else ""
        body.extend(f"{extra}{line}" for line in text.lines)
    source = "".join(
        [
            f"def _rule({header}):\n",
            *(f"    {line}\n" for line in prologue),
            *(f"{line}\n" for line in body),
            f"    return {result}\n",
        ]
    )
    defined = define(source, namespace, f"{label} (whole)", span)
    rule: GeneratedRule = defined["_rule"]
    return rule


def _indentation(line: str) -> str:
    """The indentation of the line after `line`."""
    leading = line[: len(line) - len(line.lstrip(" "))]
    return f"{leading}    " if line.endswith(":") else leading
