"""Helpers shared by test modules (test modules do not import each other).

One module per subject: `helpers.rover` (the shipped rover domain),
`helpers.strategies` (random knowledge and scenes), `helpers.mooring` (the
shipped PID domain), `helpers.faults` (a
scenario whose expressions fail numerically), `helpers.worlds` (worlds and
executions), `helpers.risk` (a scenario whose plan is risky in noise),
`helpers.sweeps`, `helpers.tasks` (the task planner's line worlds),
`helpers.processes` (programs in subprocesses), `helpers.copies` (shipped
scenarios changed for a test), `helpers.lsp` (a scripted language-server
client) and `helpers.expected` (golden files of messages). Tests import
what they need from
`helpers` itself.
"""

from __future__ import annotations

from helpers.copies import misspelt_vacuum, rover_copy
from helpers.expected import expected_text
from helpers.faults import FAULTY_DEFAULTS, FAULTY_KNOWLEDGE, faulty_scenario
from helpers.lsp import LspClient
from helpers.mooring import THRUST, ProcessWorld, boat_x, holding, mooring
from helpers.processes import FAR, KILLED_WRITE, bounded_run
from helpers.risk import (
    NOISY,
    WIDE_SKILL,
    drifting_scenario,
    narrow_scenario,
    wide_scenario,
)
from helpers.rover import intention, primary_target, rover, run, start_state
from helpers.strategies import (
    NUMBERS,
    SYMBOLS,
    Writer,
    compiled,
    knowledge,
    random_problem,
    reference_or_error,
    scene_values,
    scenes,
)
from helpers.sweeps import stored, write
from helpers.tasks import LINE, TWO_PLACES
from helpers.worlds import MOVE, TURN, drain_world, number, straight_scenario

__all__ = [
    "THRUST",
    "ProcessWorld",
    "boat_x",
    "holding",
    "mooring",
    "misspelt_vacuum",
    "rover_copy",
    "rover",
    "start_state",
    "intention",
    "primary_target",
    "run",
    "NUMBERS",
    "SYMBOLS",
    "Writer",
    "knowledge",
    "scene_values",
    "scenes",
    "compiled",
    "random_problem",
    "reference_or_error",
    "FAULTY_KNOWLEDGE",
    "FAULTY_DEFAULTS",
    "faulty_scenario",
    "MOVE",
    "TURN",
    "number",
    "straight_scenario",
    "drain_world",
    "NOISY",
    "narrow_scenario",
    "drifting_scenario",
    "WIDE_SKILL",
    "wide_scenario",
    "write",
    "stored",
    "LINE",
    "TWO_PLACES",
    "KILLED_WRITE",
    "FAR",
    "bounded_run",
    "LspClient",
    "expected_text",
]
