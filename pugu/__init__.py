"""pugu: the PUG/U cognitive architecture for embodied agents.

Knowledge (concepts, skills, motives, processes) is written in a small
s-expression language; pugu infers beliefs, simulates intentions, and plans
motions and tasks with it. The Python API (`pugu.api`)::

    import pugu

    problem = pugu.load_scenario("rover/navigation")
    state = pugu.infer(problem)
    run = pugu.simulate(problem, "(turn-to-oblique R1 O1)")
    result = pugu.plan(problem)

The names `infer` and `simulate` here are the API functions; the engine
modules of the same names are still imported as ``from pugu.inference import
infer`` and ``from pugu.simulation import simulate``.
"""

from __future__ import annotations

__version__ = "0.1.0"

from pugu.api import Trajectory, infer, load_scenario, plan, simulate  # noqa: E402
from pugu.kb.load import Problem  # noqa: E402
from pugu.mind.intentions import Intention, Target  # noqa: E402
from pugu.mind.state import State  # noqa: E402
from pugu.plans import PlanResult, PlanStatus, TaskPlan  # noqa: E402

__all__ = [
    "Intention",
    "PlanResult",
    "PlanStatus",
    "Problem",
    "State",
    "Target",
    "TaskPlan",
    "Trajectory",
    "__version__",
    "infer",
    "load_scenario",
    "plan",
    "simulate",
]
