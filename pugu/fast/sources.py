"""The source of every function the fast tier generates for a knowledge base.

For a user who wants to read, diff or step through what pugu runs:
`sources` makes every generated part of the knowledge (`pugu.fast.compiled`)
and gives each function's source by a file name that says what it is. The
text is what Python compiled (`pugu.expr.codegen.define` registers it with
`linecache`, which is also how tracebacks and pdb show it). ``pugu check
--emit DIR`` writes them out.
"""

from __future__ import annotations

import linecache
import re
from collections.abc import Callable

from pugu.fast.compiled import compiled
from pugu.kb.knowledge_base import KnowledgeBase
from pugu.kb.model import EntityPattern


def sources(kb: KnowledgeBase) -> dict[str, str]:
    """File name -> source of each generated function of `kb`, in a stable order.

    Names are ``concept-NN-NAME.py``, ``skill-NN-NAME.py``, ``concepts.py``
    (the simple strata fused), ``simulation-loop.py`` (which inlines the
    motives and processes) and ``simulation-loop-columns-TYPE.py``, the loop
    that runs the rules over a type on its columns when a scene has many of
    its entities (`pugu.fast.columns`); a part the generators leave out has
    no file.
    """
    code = compiled(kb)
    found: dict[str, str] = {}
    for concept, made in zip(kb.concepts, code.concepts, strict=True):
        if made is not None:
            _add(found, f"concept-{concept.rule.order:02d}-{concept.name}", made[0])
    for skill in kb.skills:
        binder = code.skill(skill)
        if binder is not None:
            _add(found, f"skill-{skill.rule.order:02d}-{skill.name}", binder)
    fused = code.fused
    if fused is not None:
        _add(found, "concepts", fused)
    loop = code.loop()
    if loop is not None:
        _add(found, "simulation-loop", loop)
        for kind in _entity_types(kb):
            wide = code.loop(frozenset({kind}))
            if wide is not None:
                _add(found, f"simulation-loop-columns-{kind}", wide)
    return found


def _entity_types(kb: KnowledgeBase) -> list[str]:
    """The types the rules' entity patterns name, sorted."""
    rules = [c.rule for c in kb.concepts] + [m.rule for m in kb.motives]
    rules += [p.rule for p in kb.processes]
    return sorted(
        {
            pattern.kind
            for rule in rules
            for pattern in (*rule.elements, *rule.conditions)
            if isinstance(pattern, EntityPattern)
        }
    )


def _add(found: dict[str, str], name: str, function: Callable[..., object]) -> None:
    """Add `function`'s source, if it has one in `linecache`, as ``NAME.py``."""
    code = getattr(function, "__code__", None)
    if code is None:
        return  # a fixed Python function (no rules to fuse), not generated
    lines = linecache.getlines(code.co_filename)
    if lines:  # as compiled, so line numbers match tracebacks
        found[f"{re.sub(r'[^A-Za-z0-9_.-]', '_', name)}.py"] = "".join(lines)
