"""The task planner (`pugu.task.plan_task`, paper 4.1; docs/architecture.md).

Most tests plan on a small line world written here: a robot ``R1`` on a line
(``^x``), places ``P1`` at 3 and ``P2`` at -2 with a flag each. ``go`` drives
to a place once the robot is ``ready`` (warmed up by ``warm-up``);
``raise-flag`` needs the robot at the place. Raising a flag pays 10, being at
a place 5 (achievement motives). Driving moves one unit a cycle, so the
number of states of each motion plan is known. The line world plans in the
paper's mode (depth first in goal order, no forward-chaining fallback)
unless a test asks otherwise, so that these tests pin the paper's search;
tests of the utility-guided search and of the fallback set them. The last
test checks how the plan trees of every shipped scenario fit together.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from helpers import LINE

import pugu
from pugu.domains import DOMAINS_DIR
from pugu.kb.load import Problem
from pugu.plans import PlanNode, PlanResult, PlanStatus, Role, TaskPlan
from pugu.task import plan_task
from pugu.trace.events import TaskNode
from pugu.trace.tracer import ListTracer

BOTH_FLAGS = "(flagged ^id P1) (flagged ^id P2)"


def line(
    folder: Path,
    goals: str,
    x: float = 0.0,
    warmth: float = 1.0,
    **settings: int,
) -> Problem:
    """The line world with these goals, start and settings (the paper's mode)."""
    path = folder / "line.pug"
    path.write_text(LINE.format(goals=goals, x=x, warmth=warmth), encoding="utf-8")
    return pugu.load_scenario(path, **{**PAPER, **settings})


PAPER = {"utility_guided": 0, "forward_search_depth": 0}
"""The paper's search: depth first in goal order, no forward chaining."""


def planned(problem: Problem) -> tuple[PlanResult, list[TaskNode]]:
    """The planner's result and the task-node events it reported."""
    tracer = ListTracer()
    result = plan_task(problem, tracer)
    return result, [e for e in tracer.events if isinstance(e, TaskNode)]


def go(*args: str) -> pugu.Intention:
    return pugu.Intention("go", args)


def warm_up(*args: str) -> pugu.Intention:
    return pugu.Intention("warm-up", args)


def raise_flag(*args: str) -> pugu.Intention:
    return pugu.Intention("raise-flag", args)


def shape(plan: TaskPlan) -> list[tuple[str, int]]:
    """Each motion plan's primary intention and its number of states."""
    return [(m.primary.text(), m.steps) for m in plan.motion_plans]


def texts(node: PlanNode) -> tuple[str, ...]:
    return tuple(g.text() for g in node.goals)


def test_a_goal_that_already_holds_is_solved_by_an_empty_plan(tmp_path: Path) -> None:
    result, nodes = planned(line(tmp_path, "(at ^id (R1 P1))", x=3.0))
    assert result.status is PlanStatus.SOLVED
    (plan,) = result.plans
    assert plan.complete and plan.motion_plans == () and plan.steps == 0
    root = plan.root
    assert (root.down, root.motion, root.right) == (None, None, None)
    assert root.final == root.initial
    assert result.stats.nodes == 1 and result.stats.simulations == 0
    assert [n.status for n in nodes] == ["expanded", "solved"]


def test_a_goal_no_skill_targets_has_no_plan(tmp_path: Path) -> None:
    result, nodes = planned(line(tmp_path, "(lost ^id R1)"))
    assert result.status is PlanStatus.NO_PLAN
    assert result.plans == () and result.limit is None
    assert result.stats.nodes == 1 and result.stats.simulations == 0
    assert [(n.status, n.reason) for n in nodes] == [
        ("expanded", None),
        ("failed", "no candidate intention succeeded"),
    ]


def test_an_intention_whose_conditions_hold_needs_no_down_subproblem(
    tmp_path: Path,
) -> None:
    result, _ = planned(line(tmp_path, "(at ^id (R1 P1))"))
    (plan,) = result.plans
    assert shape(plan) == [("(go R1 P1)", 4)]  # x = 0, 1, 2, 3
    assert plan.root.down is None and plan.root.right is None
    assert plan.utility == 5.0 and plan.average_utility == 5.0 / 4


def test_unmet_conditions_are_the_goals_of_a_down_subproblem_solved_first(
    tmp_path: Path,
) -> None:
    result, nodes = planned(line(tmp_path, "(at ^id (R1 P1))", warmth=0.0))
    assert result.status is PlanStatus.SOLVED
    (plan,) = result.plans
    assert shape(plan) == [("(warm-up R1)", 3), ("(go R1 P1)", 4)]
    root = plan.root
    assert root.role is Role.TOP and texts(root) == ("(at ^id (R1 P1))",)
    assert root.motion is not None and root.motion.primary == go("R1", "P1")
    down = root.down
    assert down is not None and down.role is Role.DOWN
    assert texts(down) == ("(ready ^id R1)",)  # go's :conditions
    assert down.initial == root.initial
    assert down.motion is not None and down.motion.primary == warm_up("R1")
    assert root.motion.start == down.final  # the motion plan starts after it
    assert root.right is None and root.final == root.motion.final
    assert [(n.node, n.parent, n.role, n.status) for n in nodes] == [
        (1, None, "top", "expanded"),
        (1, None, "top", "candidate"),
        (2, 1, "down", "expanded"),
        (2, 1, "down", "candidate"),
        (2, 1, "down", "solved"),
        (1, None, "top", "solved"),
    ]
    assert nodes[1].unmet == ("(ready ^id R1)",)


def test_remaining_goals_are_a_right_subproblem_from_the_motion_plans_end(
    tmp_path: Path,
) -> None:
    result, _ = planned(line(tmp_path, BOTH_FLAGS, max_solutions=1))
    (plan,) = result.plans
    assert plan.complete
    assert shape(plan) == [
        ("(go R1 P1)", 4),
        ("(raise-flag R1 P1)", 2),
        ("(go R1 P2)", 6),  # x = 3 down to -2
        ("(raise-flag R1 P2)", 2),
    ]
    root = plan.root
    assert root.motion is not None and root.motion.primary == raise_flag("R1", "P1")
    assert root.down is not None and root.down.motion is not None
    assert root.down.motion.primary == go("R1", "P1")
    right = root.right
    assert right is not None and right.role is Role.RIGHT
    assert right.goals == root.goals  # the same goals, one of them now met
    assert right.initial == root.motion.final
    assert right.motion is not None and right.motion.primary == raise_flag("R1", "P2")
    assert right.down is not None and right.down.role is Role.DOWN
    assert right.right is None
    assert root.final == right.final


def test_each_goal_order_is_a_plan_and_the_better_average_ranks_first(
    tmp_path: Path,
) -> None:
    result, _ = planned(line(tmp_path, BOTH_FLAGS))
    assert result.status is PlanStatus.SOLVED
    first, second = result.plans
    assert [m.primary.text() for m in first.motion_plans] == [
        "(go R1 P2)",
        "(raise-flag R1 P2)",
        "(go R1 P1)",
        "(raise-flag R1 P1)",
    ]
    assert [m.primary.text() for m in second.motion_plans][:2] == [
        "(go R1 P1)",
        "(raise-flag R1 P1)",
    ]
    assert (first.utility, first.steps) == (20.0, 13)
    assert (second.utility, second.steps) == (20.0, 14)
    assert first.average_utility == pytest.approx(20 / 13)
    assert second.average_utility == pytest.approx(20 / 14)


def test_the_search_stops_after_max_solutions_complete_plans(tmp_path: Path) -> None:
    every, _ = planned(line(tmp_path, BOTH_FLAGS))
    one, _ = planned(line(tmp_path, BOTH_FLAGS, max_solutions=1))
    assert len(every.plans) == 2 and len(one.plans) == 1
    assert one.status is PlanStatus.SOLVED
    assert one.stats.nodes < every.stats.nodes
    assert one.plans[0].motion_plans == every.plans[1].motion_plans  # found first


def test_a_candidate_over_the_motion_plan_limit_is_cut(tmp_path: Path) -> None:
    problem = line(tmp_path, "(at ^id (R1 P1))", warmth=0.0, max_motion_plans=1)
    result, nodes = planned(problem)
    assert result.status is PlanStatus.NO_PLAN and result.plans == ()
    assert result.stats.simulations == 0  # cut before any motion planning
    cut = [n for n in nodes if n.reason == "motion-plan limit"]
    assert [(n.role, n.intention) for n in cut] == [("down", "(warm-up R1)")]


def test_a_right_subproblem_left_unsolved_leaves_a_partial_plan(
    tmp_path: Path,
) -> None:
    result, _ = planned(line(tmp_path, BOTH_FLAGS, max_motion_plans=3))
    assert result.status is PlanStatus.PARTIAL
    assert [shape(p) for p in result.plans] == [
        [("(go R1 P2)", 3), ("(raise-flag R1 P2)", 2)],
        [("(go R1 P1)", 4), ("(raise-flag R1 P1)", 2)],
    ]
    assert not any(p.complete for p in result.plans)
    assert all(p.root.right is None for p in result.plans)
    assert [p.utility for p in result.plans] == [10.0, 10.0]


def test_the_node_limit_returns_the_plans_found_so_far(tmp_path: Path) -> None:
    result, _ = planned(line(tmp_path, BOTH_FLAGS, node_limit=4))
    assert result.status is PlanStatus.LIMIT_REACHED
    assert result.limit == "node-limit" and result.stats.nodes == 4
    (plan,) = result.plans
    assert plan.complete and len(plan.motion_plans) == 4


def test_plans_with_the_same_motion_plans_are_returned_once(tmp_path: Path) -> None:
    # Raising P1's flag (after a down subproblem to get there) meets both
    # goals; so does going to P1, then raising the flag in a right
    # subproblem: two solutions with one sequence of motion plans.
    result, nodes = planned(line(tmp_path, "(flagged ^id P1) (at ^id (R1 P1))"))
    solved = [(n.role, n.intention) for n in nodes if n.status == "solved"]
    assert ("top", "(raise-flag R1 P1)") in solved
    assert ("right", "(raise-flag R1 P1)") in solved
    (plan,) = result.plans
    assert shape(plan) == [("(go R1 P1)", 4), ("(raise-flag R1 P1)", 2)]
    assert plan.utility == 15.0


# make-q needs p and r; make-p needs nothing, make-r needs q. Making p first,
# the right subproblem that still needs r gets a down subproblem whose goal
# is q, the top problem's goal, in another state (p holds): a goal loop.
# Trying make-r first, the down subproblem for q is in the top's own state
# (nothing was done yet): a state loop.
LOOP = """
(concepts
  ((p ^id ?r) :elements ((robot ^id ?r ^a ?a))
   :veracity (cond ((>= ?a 1.0) 1.0) (t 0.0)))
  ((q ^id ?r) :elements ((robot ^id ?r ^b ?b))
   :veracity (cond ((>= ?b 1.0) 1.0) (t 0.0)))
  ((r ^id ?r) :elements ((robot ^id ?r ^c ?c))
   :veracity (cond ((>= ?c 1.0) 1.0) (t 0.0))))
(skills
  ((make-q ?r) :elements ((robot ^id ?r)) :conditions ((p ^id ?r) (r ^id ?r))
   :control ((robot ^id ?r ^db $MISMATCH)) :target (q ^id ?r))
  ((make-p ?r) :elements ((robot ^id ?r))
   :control ((robot ^id ?r ^da $MISMATCH)) :target (p ^id ?r))
  ((make-r ?r) :elements ((robot ^id ?r)) :conditions ((q ^id ?r))
   :control ((robot ^id ?r ^dc $MISMATCH)) :target (r ^id ?r)))
(processes
  ((grow ?r) :elements ((robot ^id ?r ^da ?x ^db ?y ^dc ?z))
   :changes ((robot ^id ?r ^a ?x ^b ?y ^c ?z))))
(scenario loop
  :percepts ((robot ^id R1 ^a 0.0 ^b 0.0 ^c 0.0))
  :controls ((robot ^da (0.0 1.0) ^db (0.0 1.0) ^dc (0.0 1.0)))
  :goals ((q ^id R1)))
"""


def test_goal_loops_and_state_loops_fail(tmp_path: Path) -> None:
    path = tmp_path / "loop.pug"
    path.write_text(LOOP, encoding="utf-8")
    result, nodes = planned(pugu.load_scenario(path, **PAPER))
    assert result.status is PlanStatus.NO_PLAN and result.plans == ()
    loops = [
        (n.node, n.parent, n.role, n.goals, n.reason)
        for n in nodes
        if n.reason and "loop" in n.reason
    ]
    assert loops == [
        (4, 3, "down", ("(q ^id R1)",), "goal loop: same goals as an ancestor"),
        (
            5,
            2,
            "down",
            ("(q ^id R1)",),
            "state loop: same goals and satisfied beliefs as an ancestor",
        ),
    ]
    assert [n.role for n in nodes if n.node == 3][0] == "right"


SHIPPED = sorted(
    f"{path.parent.parent.name}/{path.stem}"
    for path in DOMAINS_DIR.glob("*/scenarios/*.pug")
)


def check_node(problem: Problem, node: PlanNode, complete: bool) -> int:
    """Check how `node` and its subplans fit together; its motion plans."""
    threshold = problem.settings.satisfaction_threshold

    def holds(goal: pugu.Target, state: pugu.State) -> bool:
        return state.satisfied(goal.key, threshold, goal.negated)

    if complete:
        assert all(holds(g, node.final) for g in node.goals)
    motion = node.motion
    if motion is None:  # solved where it stands
        assert all(holds(g, node.initial) for g in node.goals)
        assert node.down is None and node.right is None
        assert node.final == node.initial
        return 0
    # a motion plan of forward chaining need not be for one of the goals
    assert node.forward or motion.target in node.goals
    assert not holds(motion.target, node.initial)
    count = 1
    if node.down is None:
        assert motion.start == node.initial
    else:
        down = node.down
        assert down.role is Role.DOWN and down.initial == node.initial
        assert not all(holds(g, down.initial) for g in down.goals)  # unmet ones
        assert motion.start == down.final
        count += check_node(problem, down, True)
    if node.right is None:
        assert node.final == motion.final
    else:
        right = node.right
        assert right.role is Role.RIGHT and right.goals == node.goals
        assert right.initial == motion.final and node.final == right.final
        count += check_node(problem, right, complete)
    return count


@pytest.mark.parametrize("guided", [0, 1, 2])
@pytest.mark.parametrize("name", SHIPPED)
def test_the_plan_trees_of_every_shipped_scenario_fit_together(
    name: str, guided: int
) -> None:
    """In each search mode (``utility-guided``), at the other defaults."""
    problem = pugu.load_scenario(name, utility_guided=guided)
    result = plan_task(problem)
    assert result.status is PlanStatus.SOLVED
    settings = problem.settings
    assert 1 <= len(result.plans) <= settings.max_solutions
    start = pugu.infer(problem)
    signatures = set()
    for plan in result.plans:
        root = plan.root
        assert plan.complete and root.role is Role.TOP and root.initial == start
        assert [g.text() for g in root.goals] == [g.text for g in problem.goals]
        motions = plan.motion_plans
        assert check_node(problem, root, True) == len(motions)
        assert 1 <= len(motions) <= settings.max_motion_plans
        assert plan.steps == sum(m.steps for m in motions)
        assert plan.utility == sum(m.utility for m in motions)
        signatures.add(tuple(m.intentions for m in motions))
    assert len(signatures) == len(result.plans)
    averages = [p.average_utility for p in result.plans]
    assert averages == sorted(averages, reverse=True)
