"""Surprises: a change to the world's true state at a cycle.

``add:O9:x,y,r@40`` adds obstacle O9 of radius r at (x, y) at cycle 40;
``move:O2:x,y@25`` moves O2 to (x, y) at cycle 25, in world coordinates (the
robot's start at the origin, x ahead and y to the left; in the knowledge
world, the entity's ``^x`` and ``^y``). ``set:C1:dirt=0.5@10`` sets an
attribute of an entity to a number (or a symbol) at cycle 10, and
``remove:O1@12`` takes an entity out of the world at cycle 12. Which
entities and attributes a surprise may name is checked against the scenario
(`pugu.world.surprise_check`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from pugu.errors import PugError
from pugu.lang.reader import BadNumber, number_value
from pugu.lang.syntax import Value

ACTIONS = ("add", "move", "set", "remove")
GRAMMAR = "add:ID:x,y,r@N, move:ID:x,y@N, set:ID:ATTR=VALUE@N or remove:ID@N"
_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_.+*/<>=!?-]*\Z")


@dataclass(frozen=True, slots=True)
class Surprise:
    """One change to the world at a cycle; `radius` is None but for an add.

    A ``set`` names its attribute and value (`x` and `y` are 0); a
    ``remove`` has neither.
    """

    action: str
    ident: str
    x: float
    y: float
    radius: float | None
    cycle: int
    attr: str | None = None
    value: Value | None = None

    def text(self) -> str:
        """The surprise as it is written on the command line."""
        if self.action == "set":
            middle = f":{self.attr}={self.value}"
        elif self.action == "remove":
            middle = ""
        else:
            size = "" if self.radius is None else f",{self.radius:g}"
            middle = f":{self.x:g},{self.y:g}{size}"
        return f"{self.action}:{self.ident}{middle}@{self.cycle}"


def parse_surprise(text: str) -> Surprise:
    """The surprise a ``--surprise`` value names; PugError on a bad one."""
    head, at, cycle = text.partition("@")
    parts = head.split(":")
    if not at or parts[0] not in ACTIONS or len(parts) != _parts(parts[0]):
        raise PugError(f"bad surprise {text!r}: expected {GRAMMAR}")
    try:
        when = int(cycle)
    except ValueError:
        raise PugError(f"bad number in surprise {text!r}") from None
    if when < 0:
        raise PugError(f"bad surprise {text!r}: the cycle must not be negative")
    action, ident = parts[0], parts[1]
    if not ident:
        raise PugError(f"bad surprise {text!r}: expected an entity id after {action}:")
    if action == "remove":
        return Surprise(action, ident, 0.0, 0.0, None, when)
    if action == "set":
        attr, value = _assignment(text, parts[2])
        return Surprise(action, ident, 0.0, 0.0, None, when, attr, value)
    try:
        numbers = [float(n) for n in parts[2].split(",")]
    except ValueError:
        raise PugError(f"bad number in surprise {text!r}") from None
    wanted = 3 if action == "add" else 2
    if len(numbers) != wanted:
        raise PugError(f"bad surprise {text!r}: {action} takes {wanted} numbers")
    radius = numbers[2] if action == "add" else None
    return Surprise(action, ident, numbers[0], numbers[1], radius, when)


def _parts(action: str) -> int:
    return 2 if action == "remove" else 3


def _assignment(text: str, part: str) -> tuple[str, Value]:
    """``ATTR=VALUE``: the value is a number of the language, or a symbol."""
    attr, sep, raw = part.partition("=")
    attr, raw = attr.strip().lstrip("^"), raw.strip()
    if not sep or not _NAME.match(attr) or not raw:
        raise PugError(f"bad surprise {text!r}: set takes ATTR=VALUE, such as dirt=0.5")
    try:
        return attr, number_value(raw)
    except BadNumber as error:
        if _NAME.match(raw) and not raw[0].isdigit():
            return attr, raw
        raise PugError(
            f"bad value {raw!r} in surprise {text!r}: expected {error.expected} "
            "or a symbol"
        ) from None
