"""The Python API (`pugu.api`): the same records as the command line."""

from __future__ import annotations

import importlib
import pkgutil
import types
from pathlib import Path

import pytest

import pugu
from pugu.domains import resolve
from pugu.errors import PugDefinitionError, PugError, PugScenarioError
from pugu.mind.intentions import Intention, Target
from pugu.mind.state import State
from pugu.plans import PlanResult, PlanStatus
from pugu.simulation import Ending
from pugu.trace.events import SimulationFinished, TaskNode
from pugu.trace.tracer import ListTracer


def test_public_names_are_exported() -> None:
    assert set(pugu.__all__) >= {"load_scenario", "infer", "simulate", "plan"}
    for name in pugu.__all__:
        assert getattr(pugu, name) is not None


def test_no_package_attribute_shadows_a_submodule() -> None:
    # pugu.infer and pugu.simulate are the API functions; the engine modules
    # are pugu.inference and pugu.simulation, so no name means two things.
    assert callable(pugu.infer) and callable(pugu.simulate)
    for package in [pugu, *_subpackages(pugu)]:
        for info in pkgutil.iter_modules(package.__path__):
            found = getattr(package, info.name, None)
            if found is not None:
                module = importlib.import_module(f"{package.__name__}.{info.name}")
                assert found is module, f"{package.__name__}.{info.name}"


def _subpackages(package: types.ModuleType) -> list[types.ModuleType]:
    return [
        importlib.import_module(f"{package.__name__}.{info.name}")
        for info in pkgutil.iter_modules(package.__path__)
        if info.ispkg
    ]


def test_load_scenario_by_shipped_name_or_path() -> None:
    by_name = pugu.load_scenario("rover/navigation")
    by_path = pugu.load_scenario(resolve("rover/navigation"))
    assert by_name.name == by_path.name == "navigation"
    assert by_name.goals == by_path.goals


def test_settings_by_keyword_and_by_mapping() -> None:
    problem = pugu.load_scenario(
        "rover/obstacles", {"avoid-gain": 120, "max-solutions": 1}, step_limit=200
    )
    assert problem.settings.parameter("avoid-gain") == 120.0
    assert problem.settings.max_solutions == 1
    assert problem.settings.step_limit == 200
    keyword = pugu.load_scenario("rover/obstacles", {"avoid-gain": 100}, avoid_gain=95)
    assert keyword.settings.parameter("avoid-gain") == 95.0


@pytest.mark.parametrize(
    ("overrides", "message"),
    [
        ({"no-such-setting": 1}, "unknown setting"),
        ({"step-limit": 0}, "out of range"),
        ({"step-limit": True}, "expected a number or a symbol"),
    ],
)
def test_bad_settings_raise_located_errors(
    overrides: dict[str, object], message: str
) -> None:
    with pytest.raises(PugScenarioError, match=message):
        pugu.load_scenario("rover/navigation", overrides)  # type: ignore[arg-type]


def test_missing_scenario_is_a_pug_error() -> None:
    with pytest.raises(PugError, match="no such file or shipped scenario"):
        pugu.load_scenario("rover/nowhere")


def test_a_file_with_errors_does_not_load(tmp_path: Path) -> None:
    path = tmp_path / "bad.pug"
    path.write_text("(scenario bad :goals ((nothing ^id X)))\n", encoding="utf-8")
    with pytest.raises(PugDefinitionError, match="unknown concept"):
        pugu.load_scenario(path)


def test_infer_gives_the_initial_state_or_that_of_given_percepts() -> None:
    problem = pugu.load_scenario("rover/obstacles")
    state = pugu.infer(problem)
    assert isinstance(state, State)
    at = state.beliefs.get(("robot-at", ("R1", "O1")))
    assert at is not None and at.veracity == pytest.approx(0.853, abs=5e-4)
    moved = [
        p.replaced({"distance": 0.6}) if p.ident == "O1" else p
        for p in state.percepts.items
    ]
    again = pugu.infer(problem, moved)
    assert again.beliefs.veracity(("robot-at", ("R1", "O1"))) == pytest.approx(0.995)
    assert pugu.infer(problem, again) == again
    assert pugu.infer(problem, again.percepts) == again


def test_simulate_by_text_gives_every_step() -> None:
    run = pugu.simulate(
        pugu.load_scenario("rover/navigation"), "(turn-to-oblique R1 O1)"
    )
    assert run.satisfied and run.ending is Ending.SATISFIED
    assert run.simulation.steps == len(run.steps) == len(run.states) == 33
    assert run.steps[0].index == 0 and run.states[-1] == run.simulation.final
    assert run.utility == 0.0


def test_simulate_with_intentions_target_and_start() -> None:
    problem = pugu.load_scenario("rover/navigation")
    turned = pugu.simulate(problem, [Intention("turn-to-oblique", ("R1", "O1"))])
    run = pugu.simulate(
        problem,
        ["(move-to R1 O1)"],
        target="(robot-facing ^id (R1 O1))",
        start=turned.simulation.final,
    )
    assert run.simulation.target == Target(("robot-facing", ("R1", "O1")))
    assert run.satisfied and run.steps[0].state == turned.simulation.final
    assert run.simulation.steps < 65


def test_simulation_that_misses_its_target_says_so() -> None:
    problem = pugu.load_scenario("rover/navigation", step_limit=10)
    run = pugu.simulate(problem, "(turn-to-oblique R1 O1)")
    assert not run.satisfied and run.ending is Ending.STEP_LIMIT
    assert run.simulation.steps == 10
    stuck = pugu.simulate(pugu.load_scenario("rover/navigation"), "(move-to R1 O1)")
    assert stuck.ending is Ending.STILL and len(stuck.steps) == 1


@pytest.mark.parametrize(
    ("intentions", "message"),
    [
        ("(fly-to R1 O1)", "unknown skill"),
        ("(move-to R1)", "takes 2 entities"),
        ([], "no intention"),
        ([Intention("fly-to", ("R1",))], "unknown skill"),
        ([Intention("move-to", ("R1",))], "takes 2 entities"),
    ],
)
def test_bad_intentions_raise(intentions: str | list[Intention], message: str) -> None:
    with pytest.raises(PugScenarioError, match=message):
        pugu.simulate(pugu.load_scenario("rover/navigation"), intentions)


def test_plan_gives_the_cli_records_and_traces() -> None:
    tracer = ListTracer()
    result = pugu.plan(pugu.load_scenario("rover/navigation"), tracer)
    assert isinstance(result, PlanResult) and result.status is PlanStatus.SOLVED
    (plan,) = result.plans
    assert [m.primary.text() for m in plan.motion_plans] == [
        "(turn-to-oblique R1 O1)",
        "(move-to R1 O1)",
    ]
    assert any(isinstance(e, TaskNode) for e in tracer.events)
    assert sum(isinstance(e, SimulationFinished) for e in tracer.events) == 2


def test_api_functions_document_themselves() -> None:
    for function in (pugu.load_scenario, pugu.infer, pugu.simulate, pugu.plan):
        assert function.__doc__ and function.__annotations__


def test_print_shows_table_3_and_repr_keeps_the_fields(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # A plain script's print(result) is what pugu plan prints (issue 24),
    # not the record's 6,700-character repr.
    from pugu.cli import main

    problem = pugu.load_scenario("rover/obstacles")
    result = pugu.plan(problem)
    assert main(["plan", "rover/obstacles"]) == 0
    assert str(result) + "\n" == capsys.readouterr().out
    assert str(result.plans[0]).startswith("Task plan: average utility 0.1163")
    first = result.plans[0].motion_plans[0]
    assert str(first.intentions[0]) == "(move-to R1 O3)"
    assert repr(first.intentions[0]) == "Intention(skill='move-to', args=('R1', 'O3'))"
    assert str(first.target) == "(robot-at ^id (R1 O3))"
    assert repr(result).startswith("PlanResult(status=<PlanStatus.SOLVED")
    assert str(pugu.infer(problem)).startswith("State: 4 percepts, 10 beliefs")
    run = pugu.simulate(problem, "(move-to R1 O3)")
    assert str(run).startswith("(move-to R1 O3) -> (robot-at ^id (R1 O3)): 84 states")


def test_print_in_a_plain_script_is_table_3(tmp_path: Path) -> None:
    script = tmp_path / "script.py"
    script.write_text(
        "import pugu\n"
        "result = pugu.plan(pugu.load_scenario('rover/navigation'))\n"
        "print(result)\n"
        "print(result.plans[0].motion_plans[1].intentions[0])\n",
        encoding="utf-8",
    )
    import subprocess
    import sys

    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, check=True
    )
    lines = done.stdout.splitlines()
    assert lines[0].startswith("Plan 1: average utility 0.1020")
    assert lines[-2].startswith("status: solved; 1 plan")
    assert lines[-1] == "(move-to R1 O1)"
    assert len(done.stdout) < 1500
