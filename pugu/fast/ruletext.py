"""Generated rule text compiled into a function, alone or several rules fused.

A generated rule (`pugu.fast.rulegen`) is kept as a `RuleText`: its body lines,
inside the block a failed match leaves (`pugu.fast.kinds.RuleText`), with the
generated names they use. `section` (and `layout`) lay out several of them
to run in turn inside a larger function; `fuse` compiles such a section into
a function of its own (a rule alone is the case of one), and `fuse_bound` a
rule inside a function that binds some of its locals first.
"""

from __future__ import annotations

from collections.abc import Sequence

from pugu.expr.codegen import define
from pugu.fast.kinds import Generated, RuleText
from pugu.lang.span import Span

Part = tuple[tuple[str, ...], RuleText]
"""The lines to run before a rule (at the section's indentation), and its text."""


def section(
    parts: Sequence[Part], indent: str = "    "
) -> tuple[list[str], dict[str, object]]:
    """The lines running each rule's body in turn, at `indent`, and their names.

    The prologues come first (`layout`).
    """
    prologue, body, namespace = layout(parts, indent)
    return prologue + body, namespace


def layout(
    parts: Sequence[Part], indent: str = "    "
) -> tuple[list[str], list[str], dict[str, object]]:
    """The prologue and body lines of `parts` at `indent`, and their names.

    Each part's rule text goes at the indentation of the last line before
    it, or under it if that line ends with ``:``. The prologue holds each
    rule's prologue lines once, in order. The rules' locals may share
    names: each body assigns every local it reads.
    """
    namespace: dict[str, object] = {}
    prologue: list[str] = []
    body: list[str] = []
    for before, text in parts:
        namespace.update(text.namespace)
        prologue.extend(line for line in text.prologue if line not in prologue)
        body.extend(f"{indent}{line}" for line in before)
        extra = _indentation(before[-1]) if before else ""
        body.extend(f"{indent[4:]}{extra}{line}" for line in text.lines)
    return [f"{indent}{line}" for line in prologue], body, namespace


def fuse(
    parts: Sequence[Part],
    header: str,
    result: str,
    label: str,
    span: Span,
) -> Generated:
    """One function ``_rule(HEADER)`` running each rule's body in turn (`section`).

    The function returns `result`.
    """
    lines, namespace = section(parts)
    source = "".join(
        [f"def _rule({header}):\n", *(f"{line}\n" for line in lines)]
        + [f"    return {result}\n"]
    )
    defined = define(source, namespace, f"{label} (whole)", span)
    rule: Generated = defined["_rule"]
    return rule


def fuse_bound(
    text: RuleText,
    params: Sequence[str],
    setup: Sequence[str],
    header: str,
    result: str,
    label: str,
    span: Span,
) -> Generated:
    """``_bind(PARAMS) -> _rule(HEADER)``: a rule whose `params` are bound first.

    ``_bind`` runs the `setup` lines, then returns the rule (returning
    `result`), which reads `params` and what `setup` made as its closure.
    """
    lines, namespace = section([((), text)], " " * 8)
    source = "".join(
        [
            f"def _bind({', '.join(params)}):\n",
            *(f"    {line}\n" for line in setup),
            f"    def _rule({header}):\n",
            *(f"{line}\n" for line in lines),
            f"        return {result}\n",
            "    return _rule\n",
        ]
    )
    defined = define(source, namespace, f"{label} (whole)", span)
    bound: Generated = defined["_bind"]
    return bound


def _indentation(line: str) -> str:
    """The indentation of the line after `line`."""
    leading = line[: len(line) - len(line.lstrip(" "))]
    return f"{leading}    " if line.endswith(":") else leading
