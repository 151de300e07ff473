"""PID control in mental simulation and execution (issue 20).

`pugu.pid` adds each PID skill's integral and derivative terms to its
proportional control; a state carries what the intentions that applied on
the cycle before remember (`pugu.mind.pid`). The shipped ``mooring/hold-pid``
scenario runs at a capped thrust for its first ten cycles, which is where
anti-windup shows.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from helpers import (
    THRUST,
    ProcessWorld,
    boat_x,
    holding,
    intention,
    mooring,
    rover,
    run,
    start_state,
)

from pugu.cli import main
from pugu.cycle import runner
from pugu.execution.execute import execute
from pugu.inference import infer
from pugu.kb.load import load_problem
from pugu.mind.intentions import Intention, target_of
from pugu.mind.pid import PidMemory, PidTerms
from pugu.mind.semantics import changed, integrated, pid_control
from pugu.mind.state import State
from pugu.mind.steps import ActiveIntention
from pugu.pid import remembered
from pugu.processing import Processing, initial_percepts
from pugu.simulation import sample_futures
from pugu.task import plan_task

KI, KD = 0.2, 0.5
"""The shipped gains (mooring.pug's parameters)."""


def integral(state: State) -> float:
    (memory,) = state.memory
    ((slot, value),) = memory.integrals
    assert slot == THRUST
    return value


def test_integral_starts_at_zero_and_does_not_grow_while_the_thrust_is_capped() -> None:
    steps = holding(mooring())
    assert steps[0].state.memory == ()  # the intention starts with the simulation
    for step in steps[:10]:  # the summed thrust exceeds the cap of 0.3
        (active,) = step.active
        assert active.controls[0][1] > 0.3
        assert dict(step.controls)[THRUST] == 0.3
        assert integral(steps[step.index + 1].state) == 0.0
    (active,) = steps[10].active
    assert active.controls[0][1] < 0.3  # below the cap: the integral grows
    assert integral(steps[11].state) == KI * active.mismatch


def test_without_anti_windup_the_integral_would_have_grown() -> None:
    # the capped cycles' growth, had it been kept: 0.2 per cycle at mismatch 1
    steps = holding(mooring())
    growth = sum(KI * step.active[0].mismatch for step in steps[:10])
    assert growth > 1.5
    assert max(integral(step.state) for step in steps[1:]) < 0.2


def test_derivative_is_the_change_of_the_mismatch_times_its_gain() -> None:
    steps = holding(mooring())
    first = steps[0].active[0]
    assert first.controls[0][1] == 1.0 + KI * 1.0  # no derivative on the first cycle
    for before, step in zip(steps, steps[1:-1], strict=False):
        (active,) = step.active
        previous = before.active[0].mismatch
        kept = integral(step.state)
        expected = pid_control(
            active.mismatch,  # hold-gain 1, ?side 1
            kept + KI * active.mismatch,
            KD,
            changed(active.mismatch, previous),
        )
        assert active.controls[0][1] == expected
    assert steps[5].active[0].controls[0][1] == pytest.approx(
        0.925 + 0.2 * 0.925 + 0.5 * (0.925 - 1.0)
    )


def test_the_rules_of_integration() -> None:
    assert integrated(1.0, 0.5, 0.4, -0.3, 0.3) == 1.0  # capped high, growing up
    assert integrated(1.0, -0.5, 0.4, -0.3, 0.3) == 0.5  # capped high, unwinding
    assert integrated(1.0, -0.5, -0.4, -0.3, 0.3) == 1.0  # capped low, growing down
    assert integrated(1.0, 0.5, 0.2, -0.3, 0.3) == 1.5  # within the caps
    assert integrated(1.0, 0.5, 1e9, -math.inf, math.inf) == 1.5  # undeclared
    assert changed(0.4, None) == 0.0 and changed(0.4, 0.5) == pytest.approx(-0.1)


def test_an_intention_that_did_not_apply_last_cycle_starts_afresh() -> None:
    problem = mooring()
    pid = Intention("hold-pid", ("B1", "M1"))
    other = Intention("hold-pid", ("B1", "M2"))
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    processing = Processing.of(problem, (pid,))
    remembered_other = (PidMemory(other, 0.1, ((THRUST, 5.0),)),)
    fresh = processing.controls(state)
    stale = processing.controls(State(state.percepts, state.beliefs, remembered_other))
    assert fresh == stale  # another intention's memory is not this one's
    kept = (PidMemory(pid, 0.5, ((THRUST, 5.0),)),)
    with_memory = processing.controls(State(state.percepts, state.beliefs, kept))
    value = with_memory[1][0].controls[0][1]
    assert value == pid_control(1.0, 5.0 + KI, KD, 1.0 - 0.5)
    # only the intentions that applied on a cycle are remembered after it
    applied = ActiveIntention(
        pid, 0.5, ((THRUST, 1.0),), PidTerms(((THRUST, 0.0, 0.1),))
    )
    plain = ActiveIntention(Intention("hold", ("B1", "M1")), 0.5, ((THRUST, 1.0),))
    assert remembered([plain], {THRUST: 1.0}, processing.caps) == ()
    assert remembered([applied, plain], {THRUST: 0.2}, processing.caps) == (
        PidMemory(pid, 0.5, ((THRUST, 0.1),)),
    )


def test_each_motion_plan_starts_its_memory_afresh() -> None:
    problem = mooring()
    plan = plan_task(problem).plans[0]
    (motion,) = plan.motion_plans
    steps = list(motion.trajectory(problem))
    assert steps[0].state.memory == ()
    assert len(steps) == 15


def test_execution_keeps_the_memory_the_simulation_keeps() -> None:
    problem = mooring()
    predicted = holding(problem)
    world = ProcessWorld(problem)
    done = execute(problem, world)
    assert done.success and done.replans == 0
    # the off-station cost reads as a predicted collision; no better plan
    # exists, so the agent goes on as planned
    assert {d.reason for _, d in done.divergences} == {"predicted collision"}
    assert done.cycles == len(predicted) - 1
    assert [boat_x(p) for p in world.history] == [
        boat_x(s.state.percepts) for s in predicted
    ]


def test_execution_replans_with_fresh_memory() -> None:
    # the current runs at 8 cm per cycle, where the agent expects 5: the
    # perceived boat falls behind its prediction, and the agent replans
    # from what it perceives (the current's speed among it)
    problem = mooring()
    world = ProcessWorld(problem, current=-0.08)
    done = execute(problem, world)
    assert done.success and done.replans >= 1
    assert done.divergences[0][1].reason != "plan exhausted"
    # after the last replan the world runs as the new plan predicts, which
    # holds only if the intention started again with no integral and no
    # previous mismatch, as the plan's simulation did
    last = done.plans[-1][0]
    start = len(world.history) - len(last)
    assert [boat_x(p) for p in world.history[start:]] == [
        boat_x(s.state.percepts) for s in last
    ]


def test_the_fast_tier_declines_pid_skills_only() -> None:
    problem = mooring()
    assert (
        runner(Processing.of(problem, (Intention("hold-pid", ("B1", "M1")),))) is None
    )
    assert (
        runner(Processing.of(problem, (Intention("hold", ("B1", "M1")),))) is not None
    )


def test_pid_code_is_not_emitted(tmp_path: Path) -> None:
    assert main(["check", "mooring/hold-pid", "--emit", str(tmp_path)]) == 0
    names = sorted(p.name for p in tmp_path.rglob("skill-*.py"))
    assert names == ["skill-00-hold.py"]


def test_states_of_skills_without_gains_carry_no_memory() -> None:
    problem = rover("obstacles")
    plan = plan_task(problem).plans[0]
    steps = [s for m in plan.motion_plans for s in m.trajectory(problem)]
    assert len(steps) > 50
    assert all(step.state.memory == () for step in steps)
    assert all(a.pid is None for step in steps for a in step.active)
    run(problem, start_state(problem), "move-to R1 O3")  # the fast tier takes it
    assert runner(Processing.of(problem, (intention("move-to R1 O3"),))) is not None


def test_empty_gain_fields_change_no_plan(tmp_path: Path) -> None:
    from pugu.domains import resolve

    source = resolve("rover/rover").read_text(encoding="utf-8")
    marked = source.replace(
        ":target (robot-at ^id (?r ?o))",
        ":integral () :derivative () :target (robot-at ^id (?r ?o))",
        1,
    )
    assert marked != source
    (tmp_path / "rover.pug").write_text(marked, encoding="utf-8")
    scenario = resolve("rover/navigation").read_text(encoding="utf-8")
    (tmp_path / "navigation.pug").write_text(
        scenario.replace('"../rover.pug"', '"rover.pug"'), encoding="utf-8"
    )
    with_fields = plan_task(load_problem(tmp_path / "navigation.pug"))
    without = plan_task(rover("navigation"))
    assert repr(with_fields.plans) == repr(without.plans)
    assert (
        repr(with_fields.stats).split("seconds")[0]
        == repr(without.stats).split("seconds")[0]
    )
    assert intention("move-to R1 O1") in {
        i for p in without.plans for m in p.motion_plans for i in m.intentions
    }


def test_without_anti_windup_the_boat_overshoots(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The figures of the mooring README: the rule replaced by plain summing."""
    kept = holding(mooring())
    monkeypatch.setattr(
        "pugu.pid.integrated", lambda integral, growth, *_: integral + growth
    )
    wound = holding(mooring())
    assert len(kept) == 15 and len(wound) == 34
    assert max(boat_x(s.state.percepts) for s in kept) < 3.11
    assert max(boat_x(s.state.percepts) for s in wound) == pytest.approx(4.96, abs=0.01)


def test_a_sampled_future_keeps_what_pid_intentions_remember() -> None:
    """With perception noise set, a future perceives each cycle's state again;
    the boat has no ^distance or ^angle to blur, so its one future must be
    the deterministic run. (Found in review: the state perceived again lost
    the memory, so each cycle's integral started at 0.)"""
    problem = mooring(plan_samples=1, plan_dist_noise=0.01)
    plain = holding(mooring())
    rule = problem.kb.skill("hold-pid")
    assert rule is not None
    intention = Intention("hold-pid", ("B1", "M1"))
    future = sample_futures(
        problem,
        initial_percepts(problem),
        [intention],
        target_of(rule, intention.args),
    )
    assert future.steps == (len(plain),) and future.reached == (True,)
    assert future.utilities == (math.fsum(u.value for s in plain for u in s.utilities),)
