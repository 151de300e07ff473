"""The builder for ``(positions (TYPE ^X ^Y [:radius ^R]) ...)``.

A position declaration says which two attributes of an entity type are its
coordinates in a fixed world frame (x to the right, y up, in the
domain's units) and, optionally, which attribute is its radius. Pictures
use it (`pugu.plots.positions`): with a declaration, ``pugu plot`` draws
the run in the world frame for any domain, not only for the rover's
egocentric distances and angles. The engines never read it.
"""

from __future__ import annotations

from pugu.lang.build_terms import as_list, as_symbol, describe, fail
from pugu.lang.sexpr import AtomKind, SAtom, SExpr
from pugu.lang.syntax import PositionDef

EXPECTED = "a position (TYPE ^X ^Y) or (TYPE ^X ^Y :radius ^R)"
"""What a declaration looks like, for messages."""

_OPTIONS = ("radius",)
"""The ``:keyword ^ATTRIBUTE`` options a declaration accepts."""


def build_position(sexpr: SExpr) -> PositionDef:
    """``(drone ^x ^y)`` or ``(zone ^x ^y :radius ^radius)``."""
    items = as_list(sexpr, EXPECTED).items
    if not items:
        raise fail("empty position ()", EXPECTED, sexpr)
    kind = as_symbol(items[0], f"an entity type first in {EXPECTED}")
    if len(items) < 3:
        raise fail(
            f"position of {kind} names {len(items) - 1} of its two coordinates",
            EXPECTED,
            sexpr,
        )
    x, y = (_attribute(item, kind) for item in items[1:3])
    options: dict[str, str] = {}
    rest = items[3:]
    for index in range(0, len(rest), 2):
        key = rest[index]
        if not (isinstance(key, SAtom) and key.kind is AtomKind.FIELD):
            raise fail(
                f"found {describe(key)} after the coordinates of {kind}",
                "an option :radius ^ATTRIBUTE",
                key,
            )
        if key.name not in _OPTIONS:
            raise fail(
                f"unknown option :{key.name} in the position of {kind}",
                "one of :radius",
                key,
            )
        if key.name in options:
            raise fail(f"duplicate :{key.name}", "each option once", key)
        if index + 1 >= len(rest):
            raise fail(f":{key.name} has no value", ":radius ^ATTRIBUTE", key)
        options[key.name] = _attribute(rest[index + 1], kind)
    if x == y:
        raise fail(
            f"position of {kind} uses ^{x} for both coordinates",
            "two different attributes (TYPE ^X ^Y)",
            items[2],
        )
    return PositionDef(
        kind=kind, x=x, y=y, radius=options.get("radius"), span=sexpr.span
    )


def _attribute(sexpr: SExpr, kind: str) -> str:
    if not (isinstance(sexpr, SAtom) and sexpr.kind is AtomKind.ATTRIBUTE):
        raise fail(
            f"found {describe(sexpr)} in the position of {kind}",
            "an ^attribute name such as ^x",
            sexpr,
        )
    return sexpr.name
