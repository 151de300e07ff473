"""Notebook display of records, bound late to the face that renders them.

Jupyter and the other notebook front ends show an object through its
``_repr_html_`` method, and IPython's text display goes through
``_repr_pretty_``; a plain script's ``print`` goes through ``__str__``.
The records that define them (`State` in `pugu.mind.state`; `TaskPlan` and
`PlanResult` in `pugu.plans`) sit below the faces, and a value does not
import its renderer: their methods call `html`, `pretty` and `text` here
with the name of a rendering function, which is looked up in the face
module `RENDERERS` only when a front end (or ``str``) asks for a display.
This module imports nothing of pugu, and it is the one place below the
faces that names one (docs/architecture.md, "Layers";
tests/suite/test_layers.py checks that `RENDERERS` is a face and defines every
function a record names).

Entry points: `html`, `pretty`, `text`.
"""

from __future__ import annotations

from importlib import import_module
from typing import Protocol, cast

RENDERERS = "pugu.trace.html"
"""The face module whose functions render records for notebooks."""


class _Printer(Protocol):
    def text(self, text: str) -> object: ...


def _render(renderer: str, record: object) -> str:
    """What function `renderer` of the `RENDERERS` module makes of `record`."""
    function = getattr(import_module(RENDERERS), renderer)
    return cast(str, function(record))


def html(renderer: str, record: object) -> str:
    """The HTML of `record` by function `renderer` (``"state_html"``)."""
    return _render(renderer, record)


def pretty(printer: object, renderer: str, record: object) -> None:
    """Write the text of `record` by `renderer` through IPython's printer."""
    cast(_Printer, printer).text(_render(renderer, record))


def text(renderer: str, record: object) -> str:
    """The plain text of `record` by `renderer`, for ``str`` and ``print``."""
    return _render(renderer, record)
