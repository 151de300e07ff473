"""The Python API: load a scenario, infer, simulate and plan in a few calls.

These are the functions the ``pugu`` command line runs, with the same frozen
records as results, for scripts and notebooks::

    import pugu

    problem = pugu.load_scenario("vacuum/recharge", max_solutions=2)
    state = pugu.infer(problem)                 # a State: percepts and beliefs
    run = pugu.simulate(problem, "(go-to V1 C1)")  # a Trajectory, every step kept
    result = pugu.plan(problem)                 # a PlanResult: status, ranked plans

In a Jupyter notebook a `State`, a `Trajectory`, a `TaskPlan` and a
`PlanResult` display as HTML tables (`pugu.trace.html`); IPython's text
display, and ``print`` in a plain script, print them as the command line
does (``print(result)`` is Table 3 and the status line; an `Intention`
prints as ``(move-to R1 O3)``); ``repr`` keeps every field.

Entry points: `load_scenario`, `infer`, `simulate`, `plan`, and the record
`Trajectory`.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from pugu.domains import resolve
from pugu.errors import PugScenarioError
from pugu.inference import infer as _infer
from pugu.kb.load import Problem as Problem  # exported by pugu
from pugu.kb.load import load_problem
from pugu.lang.syntax import Value
from pugu.mind.beliefs import Percept
from pugu.mind.intentions import Intention as Intention  # exported by pugu
from pugu.mind.intentions import Target as Target  # exported by pugu
from pugu.mind.intentions import target_of
from pugu.mind.state import Percepts
from pugu.mind.state import State as State  # exported by pugu
from pugu.notation import parse_intention, parse_target
from pugu.plans import PlanResult as PlanResult  # exported by pugu
from pugu.plans import PlanStatus as PlanStatus  # exported by pugu
from pugu.plans import TaskPlan as TaskPlan  # exported by pugu
from pugu.processing import initial_percepts
from pugu.simulation import Ending, Simulation, Step, summarize, trajectory
from pugu.task import plan_task
from pugu.trace.tracer import Tracer

SettingValue = float | int | str
"""A setting or parameter value as Python code gives it."""


def load_scenario(
    scenario: str | Path,
    overrides: Mapping[str, SettingValue] | None = None,
    /,
    **settings: SettingValue,
) -> Problem:
    """Read, check and compile a problem file or a shipped scenario.

    `scenario` is a path or a shipped name such as ``"rover/navigation"`` (an
    existing path wins), as on the command line. Settings and knowledge
    parameters are overridden by a mapping with their written names
    (``{"avoid-gain": 120}``) or by keywords with underscores for hyphens
    (``avoid_gain=120``); keywords win over the mapping, and both over the
    file's ``:settings``, exactly as ``--set`` does.

    Raises:
        PugError: the file is missing, does not read, or fails the checker;
            a setting is unknown or out of range.
    """
    pairs: dict[str, Value] = {}
    for name, value in (overrides or {}).items():
        pairs[name] = _setting_value(name, value)
    for name, value in settings.items():
        written = name.replace("_", "-")
        pairs[written] = _setting_value(written, value)
    return load_problem(resolve(str(scenario)), list(pairs.items()))


def _setting_value(name: str, value: SettingValue) -> Value:
    if isinstance(value, bool) or not isinstance(value, int | float | str):
        raise PugScenarioError(
            f"setting {name} = {value!r}: expected a number or a symbol"
        )
    if isinstance(value, int) and not -1e308 <= value <= 1e308:  # float() overflows
        raise PugScenarioError(f"setting {name} = {value}: expected a finite number")
    return value if isinstance(value, str) else float(value)


def infer(
    problem: Problem, percepts: Percepts | State | Iterable[Percept] | None = None
) -> State:
    """The belief closure of `percepts` (paper 4.4); by default the initial state.

    The initial percepts are the scenario's, with every declared control
    attribute at 0 unless the scenario sets it; a `State` stands for its
    percepts (its beliefs are inferred again).
    """
    return _infer(problem.kb, _percepts(problem, percepts), problem.settings)


def _percepts(
    problem: Problem, percepts: Percepts | State | Iterable[Percept] | None
) -> Percepts:
    if percepts is None:
        return initial_percepts(problem)
    if isinstance(percepts, State):
        return percepts.percepts
    if isinstance(percepts, Percepts):
        return percepts
    return Percepts.of(percepts)


@dataclass(frozen=True, slots=True)
class Trajectory:
    """A mental simulation with every step kept (paper 4.2, 4.3).

    `simulation` is the summary a motion plan keeps (steps, ending, utility,
    negative-utility sources, final state); `steps` are the simulated cycles,
    the start state first, each with its state, utilities, active intentions,
    the controls written and the process changes.
    """

    simulation: Simulation
    steps: tuple[Step, ...]

    @property
    def satisfied(self) -> bool:
        """Whether the target was reached."""
        return self.simulation.satisfied

    @property
    def ending(self) -> Ending:
        """Why the simulation stopped."""
        return self.simulation.ending

    @property
    def utility(self) -> float:
        """The sum of the utilities of every state."""
        return self.simulation.utility

    @property
    def states(self) -> tuple[State, ...]:
        """The state of every step, the start first."""
        return tuple(step.state for step in self.steps)

    def __str__(self) -> str:
        from pugu.trace.html import trajectory_text

        return trajectory_text(self.simulation, self.steps)

    def _repr_html_(self) -> str:
        from pugu.trace.html import trajectory_html

        return trajectory_html(self.simulation, self.steps)

    def _repr_pretty_(self, printer: object, cycle: bool) -> None:
        from pugu.trace.html import pretty, trajectory_text

        pretty(printer, trajectory_text(self.simulation, self.steps))


def simulate(
    problem: Problem,
    intentions: str | Intention | Sequence[str | Intention],
    target: str | Target | None = None,
    start: Percepts | State | Iterable[Percept] | None = None,
) -> Trajectory:
    """Simulate intentions from a start state until the target holds (paper 4.3).

    `intentions` is one intention or a sequence of them, each written as on
    the command line (``"(move-to R1 O1)"``) or an `Intention`; the first is
    primary. `target` (a pattern such as ``"(robot-at ^id (R1 O1))"``, or a
    `Target`) defaults to the primary intention's target; `start` to the
    scenario's initial percepts. The run stops when the target is
    satisfied, at the step limit, or when nothing changes.

    Raises:
        PugError: an unknown skill, a wrong number of entities, a bad target,
            or an evaluation error (which names the step).
    """
    if isinstance(intentions, str | Intention):
        intentions = [intentions]
    parsed = [
        i if isinstance(i, Intention) else parse_intention(i, problem.kb)
        for i in intentions
    ]
    if not parsed:
        raise PugScenarioError("no intention to simulate: expected at least one")
    goal = _target(problem, parsed[0], target)
    percepts = _percepts(problem, start)
    steps = tuple(trajectory(problem, percepts, parsed, goal))
    return Trajectory(summarize(problem, steps, percepts, parsed, goal), steps)


def _target(
    problem: Problem, primary: Intention, target: str | Target | None
) -> Target:
    if isinstance(target, Target):
        return target
    if target is not None:
        return parse_target(target)
    skill = problem.kb.skill(primary.skill)
    if skill is None:
        known = ", ".join(s.name for s in problem.kb.skills)
        raise PugScenarioError(
            f"unknown skill {primary.skill!r}: expected one of {known}"
        )
    if len(primary.args) != len(skill.params):
        raise PugScenarioError(
            f"skill {skill.name} takes {len(skill.params)} entities, found "
            f"{len(primary.args)}"
        )
    return target_of(skill, primary.args)


def plan(problem: Problem, tracer: Tracer | None = None) -> PlanResult:
    """Task planning for the problem's goals (paper 4.1): the ranked plans.

    The result carries a status (solved, partial, no plan, limit reached),
    the task plans ranked by average utility, and search statistics. With a
    `tracer` (``pugu.trace.tracer.ListTracer()`` keeps events in a list),
    every simulation, motion-plan candidate and task node is reported.
    """
    return plan_task(problem, tracer)
