"""What the generated simulation loop (`pugu.fast.loop`) calls at run time.

Beside the rules' helpers (`pugu.fast.ruleruntime.HELPERS`), the loop lists
once per run what its cycles would otherwise rebuild: the entities with
controls (`controlled`), the ids of each type's rows (`entities`), the
plan of a sequence of changes (`plan`); and it checks once that every
percept value is a float or a symbol (`plain`). `NAMES` is its namespace.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from types import MappingProxyType

from pugu.fast.decline import Decline
from pugu.fast.ruleruntime import HELPERS
from pugu.lang.syntax import MotiveKind
from pugu.mind.semantics import STILL
from pugu.mind.state import Percepts, State, new_beliefs
from pugu.mind.steps import ActiveIntention, Caps, Step, UtilityEvent


def entities(
    kind: str, rows: Sequence[tuple[str, object]]
) -> tuple[tuple[str, ...], tuple[tuple[str, str], ...]]:
    """The ids of a type's rows and their ``(type, id)`` keys, in row order."""
    return tuple(i for i, _ in rows), tuple((kind, i) for i, _ in rows)


Controlled = tuple[
    str,
    tuple[str, str],
    tuple[tuple[str, float, float, tuple[str, str, str], tuple[str, str]], ...],
]
"""An entity with controls: its type, ``(type, id)`` and each capped attribute
with its caps, its key and ``(type, attribute)``."""


def plain(percepts: Percepts) -> bool:
    """Whether every percept value is a float or a symbol (`Percepts.plain`).

    The loop's writes and changes add only floats, so in a run every value
    stays a float or a symbol, which lets it add to an old value without
    testing its type (a symbol raises). A percept set is checked once,
    however many runs start from it.
    """
    return percepts.plain


def plan(keys: Sequence[tuple[str, str, str]]) -> tuple[Planned, ...]:
    """The changes with `keys`, as runs of changes to one entity, in order.

    Each run is ``(type, (type, id), ((attr, (type, attr)), ...))``.
    """
    plan: list[Planned] = []
    for kind, ident, attr in keys:
        if plan and plan[-1][1] == (kind, ident):
            plan[-1] = (kind, plan[-1][1], (*plan[-1][2], (attr, (kind, attr))))
        else:
            plan.append((kind, (kind, ident), ((attr, (kind, attr)),)))
    return tuple(plan)


Planned = tuple[str, tuple[str, str], tuple[tuple[str, tuple[str, str]], ...]]
"""Changes to one entity: its type, ``(type, id)``, each attribute and
``(type, attribute)``."""


def controlled(
    caps: Caps, rows: Mapping[str, Sequence[tuple[str, object]]]
) -> tuple[Controlled, ...]:
    """Each entity with controls, in sorted order, with its attributes' caps and keys.

    The entities of a run never change, so the loop lists them once.
    """
    return tuple(
        (
            kind,
            (kind, ident),
            tuple((a, lo, hi, (kind, ident, a), (kind, a)) for a, lo, hi in specs),
        )
        for kind, specs in caps
        for ident, _ in rows.get(kind, ())
    )


NAMES: Mapping[str, object] = MappingProxyType(
    {
        **HELPERS,
        "_Replay": Decline,
        "_copysign": math.copysign,
        "_MISSING": object(),
        "_STILL": STILL,
        "_sorted": sorted,
        "_tuple": tuple,
        "_dict": dict,
        "_list": list,
        "_set": set,
        "_abs": abs,
        "_tnew": tuple.__new__,
        "_map": map,
        "_zip": zip,
        "_range": range,
        "_g_ACH": MotiveKind.ACHIEVEMENT,
        "_g_MAINT": MotiveKind.MAINTENANCE,
        "_entities": entities,
        "_controlled": controlled,
        "_plan": plan,
        "_iter": iter,
        "_plain": plain,
        "_Step": Step,
        "_State": State,
        "_Percepts": Percepts,
        "_new_beliefs": new_beliefs,
        "_UE": UtilityEvent,
        "_AI": ActiveIntention,
    }
)
"""The loop's namespace: the rules' helpers, these, the records it makes and a
few builtins."""
