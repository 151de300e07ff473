"""The task-planning benchmark (issue 19): its STRIPS model, replay and problems.

The solver must find the known optima; replay must accept a correct plan and
reject a wrong one; every benchmark scenario must pass ``pugu check
--strict``; and the STRIPS model's initial facts must be what pugu infers
from each scenario's percepts, which ties the two models together.
"""

from __future__ import annotations

import pytest

from benchmarks import strips, tasks
from pugu.cli import main
from pugu.domains import DOMAINS_DIR, resolve
from pugu.inference import infer
from pugu.kb.load import load_problem
from pugu.mind.semantics import satisfied
from pugu.processing import initial_percepts

SCENARIOS = sorted(
    f"{domain}/{path.stem}"
    for domain in ("blocks", "blocks-hand", "gripper", "waypoints")
    for path in (DOMAINS_DIR / domain / "scenarios").glob("*.pug")
)
"""Every scenario of the benchmark's domains, by shipped name."""


def _optimum(name: str) -> int:
    plan = strips.solve(strips.PROBLEMS[name])
    assert plan is not None
    return len(plan)


def test_the_solver_finds_the_known_optima() -> None:
    assert _optimum("blocks/sussman") == 3
    assert _optimum("blocks/reverse-3") == 3
    assert _optimum("blocks/reverse-4") == 4
    assert _optimum("gripper/two-balls") == 5
    assert _optimum("gripper/four-balls") == 11


def test_the_sussman_optimum_is_the_textbook_one() -> None:
    plan = strips.solve(strips.PROBLEMS["blocks/sussman"])
    assert plan is not None
    assert [a.text() for a in plan] == [
        "(move C A T)",
        "(move B T C)",
        "(move A T B)",
    ]


def test_the_solver_says_when_there_is_no_plan() -> None:
    model = strips.PROBLEMS["blocks/sussman"]
    impossible = strips.StripsProblem(
        "x", "blocks", model.actions, model.init, frozenset({("on", "A", "A")})
    )
    assert strips.solve(impossible) is None


SUSSMAN = [
    ("clear-off", ("A", "C", "T")),
    ("move-onto", ("B", "C")),
    ("move-onto", ("A", "B")),
]


def test_replay_accepts_a_correct_plan() -> None:
    check = strips.replay(strips.PROBLEMS["blocks/sussman"], SUSSMAN)
    assert check == strips.Replay(True, 3, None)


def test_replay_rejects_a_missing_precondition() -> None:
    check = strips.replay(strips.PROBLEMS["blocks/sussman"], SUSSMAN[1:])
    assert not check.valid and check.steps == 1
    assert check.reason is not None and "lacks [('clear', 'A')]" in check.reason


def test_replay_rejects_a_plan_that_leaves_goals_unmet() -> None:
    check = strips.replay(strips.PROBLEMS["blocks/sussman"], SUSSMAN[:2])
    assert not check.valid and check.steps == 2
    assert check.reason == "goals unmet at the end: [('on', 'A', 'B')]"


def test_replay_rejects_an_intention_with_no_action() -> None:
    model = strips.PROBLEMS["blocks/sussman"]
    assert not strips.replay(model, [("fly", ("A",))]).valid
    # C is not on B, so this clear-off is no move of the model's
    assert not strips.replay(model, [("clear-off", ("B", "C", "T"))]).valid


def test_replay_maps_gripper_intentions() -> None:
    plan = [
        ("pick", ("B1", "RA", "L")),
        ("pick", ("B2", "RA", "R")),
        ("move", ("RB",)),
        ("drop", ("B1", "RB", "L")),
        ("drop", ("B2", "RB", "R")),
    ]
    model = strips.PROBLEMS["gripper/two-balls"]
    assert strips.replay(model, plan).valid
    wrong = [("pick", ("B1", "RA", "L")), ("pick", ("B2", "RA", "L"))]
    assert not strips.replay(model, wrong).valid


def test_every_discrete_problem_has_a_scenario_and_back() -> None:
    discrete = {n for n in SCENARIOS if not n.startswith("waypoints/")}
    assert discrete == set(strips.PROBLEMS)
    assert set(tasks.ORDERING) == {n for n in SCENARIOS if n not in discrete}


@pytest.mark.parametrize("name", SCENARIOS)
def test_every_benchmark_scenario_passes_strict_check(
    name: str, capsys: pytest.CaptureFixture[str]
) -> None:
    assert main(["check", "--strict", str(resolve(name))]) == 0
    assert "no problems" in capsys.readouterr().out


@pytest.mark.parametrize("name", sorted(strips.PROBLEMS))
def test_the_models_initial_facts_are_what_pugu_infers(name: str) -> None:
    problem = load_problem(resolve(name))
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    threshold = problem.settings.satisfaction_threshold
    keys = [
        (b.key[0], *b.key[1]) for b in state.beliefs if satisfied(b.veracity, threshold)
    ]
    model = strips.PROBLEMS[name]
    assert strips.facts_of_beliefs(model, keys) == model.init


@pytest.mark.parametrize("name", sorted(strips.PROBLEMS))
def test_the_models_goals_are_the_scenarios(name: str) -> None:
    problem = load_problem(resolve(name))
    goals = {(g.predicate, *(str(i.const) for i in g.ids)) for g in problem.goals}
    assert goals == strips.PROBLEMS[name].goals


def test_a_mode_with_an_unknown_setting_is_not_available() -> None:
    problem = load_problem(resolve("blocks/sussman"))
    assert tasks.with_mode(problem, {"no-such-setting": 1}) is None
    assert tasks.with_mode(problem, {}) is not None


def test_the_harness_replays_pugus_plan_of_sussman() -> None:
    rows = tasks.discrete_rows("blocks/sussman")
    assert [r.mode for r in rows] == [m for m, _ in tasks.MODES]
    for row in rows:
        assert row.reference == "3"
        if row.result is not None and row.result.plans[0].complete:
            assert row.valid == "valid"
    assert len(tasks.rows(rows)[0]) == len(tasks.HEADER)


HAND_SUSSMAN = [
    ("unstack-off", ("A", "C")),
    ("put-away", ("H", "C")),
    ("pick-up", ("B",)),
    ("stack", ("B", "C")),
    ("pick-up", ("A",)),
    ("stack", ("A", "B")),
]
"""The hand Sussman's optimal plan as pugu's intentions (unstack C from A
as the way to clear A, put-down as the way to empty the hand)."""


def test_the_hand_sussman_optimum_is_six_actions() -> None:
    plan = strips.solve(strips.PROBLEMS["blocks-hand/sussman"])
    assert plan is not None
    assert [a.text() for a in plan] == [
        "(unstack C A)",
        "(put-down C)",
        "(pick-up B)",
        "(stack B C)",
        "(pick-up A)",
        "(stack A B)",
    ]
    assert _optimum("blocks-hand/reverse-3") == 6
    assert _optimum("blocks-hand/reverse-4") == 8


def test_replay_accepts_the_optimal_hand_plan() -> None:
    model = strips.PROBLEMS["blocks-hand/sussman"]
    assert strips.replay(model, HAND_SUSSMAN) == strips.Replay(True, 6, None)
    # the first names of the same actions replay alike
    plain = [("unstack", ("C", "A")), ("put-down", ("C",)), *HAND_SUSSMAN[2:]]
    assert strips.replay(model, plain).valid


def test_replay_rejects_wrong_hand_plans() -> None:
    model = strips.PROBLEMS["blocks-hand/sussman"]
    # A is covered (C is on it) and on the table: it cannot be picked up
    check = strips.replay(model, [("pick-up", ("A",))])
    assert not check.valid and check.steps == 0
    assert check.reason is not None and "lacks [('clear', 'A')]" in check.reason
    # the hand holds C: it cannot pick up B before putting C down
    check = strips.replay(model, [HAND_SUSSMAN[0], HAND_SUSSMAN[2]])
    assert not check.valid and check.steps == 1
    assert check.reason is not None and "('hand-empty', 'H')" in check.reason
    # A on B first leaves B on C unmet
    check = strips.replay(model, [*HAND_SUSSMAN[:2], *HAND_SUSSMAN[4:]])
    assert check.reason == "goals unmet at the end: [('on', 'B', 'C')]"
    assert not strips.replay(model, [("put-away", ("C",))]).valid


def test_the_harness_replays_pugus_plan_of_the_hand_sussman() -> None:
    rows = tasks.discrete_rows("blocks-hand/sussman")
    assert {r.reference for r in rows} == {"6"}
    default = next(r for r in rows if r.mode == "default")
    assert default.valid == "valid" and default.length == 6


@pytest.mark.slow
def test_the_whole_benchmark_runs() -> None:
    found = tasks.run()
    assert len(found) == len(tasks.MODES) * len(SCENARIOS)
    assert all(len(line) == len(tasks.HEADER) for line in tasks.rows(found))
