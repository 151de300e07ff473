"""The task planner beyond the paper's search (issue 19): fallback, counting, order.

The line world of the task-planner tests (`helpers.LINE`) again, with a concept no skill
targets (``bright``, which holds where a flag is raised) so that only forward
chaining can reach it, and a maintenance motive that makes plans through a
place cost.
"""

from __future__ import annotations

from pathlib import Path

from helpers import LINE
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import pugu
from pugu.kb.load import Problem
from pugu.plans import PlanResult, PlanStatus
from pugu.task import plan_task
from pugu.trace.events import TaskNode
from pugu.trace.tracer import ListTracer

BRIGHT = """
(concepts
  ((bright ^id ?p)
   :elements ((place ^id ?p ^flag ?f))
   :veracity (cond ((>= ?f 1.0) 1.0) (t 0.0))))
"""

COSTLY = """
(motives
  ((at ^id (?r ?p)) :conditions ((at ^id (?r ?p)) (place ^id ?p ^x ?px))
   :function (cond ((< ?px 0.0) {cost}) (t 0.0)) :type maintenance))
"""


def world(
    folder: Path,
    goals: str,
    x: float = 0.0,
    cost: float = 0.0,
    p1: float = 3.0,
    p2: float = -2.0,
    **overrides: int,
) -> Problem:
    """The line world with `bright`, a cost at the place left of 0, and settings."""
    text = LINE.format(goals=goals, x=x, warmth=1.0)
    text = text.replace("^x 3.0 ^flag", f"^x {p1} ^flag").replace(
        "^x -2.0 ^flag", f"^x {p2} ^flag"
    )
    head, scenario = text.split("(scenario line")
    body = head + BRIGHT + COSTLY.format(cost=cost)
    path = folder / "world.pug"
    path.write_text(body + "(scenario line" + scenario, encoding="utf-8")
    return pugu.load_scenario(path, **overrides)


def planned(problem: Problem) -> tuple[PlanResult, list[TaskNode]]:
    tracer = ListTracer()
    result = plan_task(problem, tracer)
    return result, [e for e in tracer.events if isinstance(e, TaskNode)]


def signatures(result: PlanResult) -> list[tuple[str, ...]]:
    return [tuple(m.primary.text() for m in p.motion_plans) for p in result.plans]


def test_forward_chaining_reaches_a_goal_no_skill_targets(tmp_path: Path) -> None:
    result, nodes = planned(world(tmp_path, "(bright ^id P1)"))
    assert result.status is PlanStatus.SOLVED
    best = result.plans[0]
    assert signatures(result)[0] == ("(go R1 P1)", "(raise-flag R1 P1)")
    assert best.complete and best.root.forward and best.root.right is not None
    assert best.root.right.forward
    assert best.held == best.root.goals and best.unmet == ()
    started = [n for n in nodes if n.status == "forward"]
    assert len(started) == 1 and started[0].role == "top"
    assert started[0].reason is not None and "forward-chaining" in started[0].reason
    assert any(n.role == "forward" and n.status == "candidate" for n in nodes)


def test_without_the_fallback_means_ends_finds_nothing(tmp_path: Path) -> None:
    result, nodes = planned(world(tmp_path, "(bright ^id P1)", forward_search_depth=0))
    assert result.status is PlanStatus.NO_PLAN and result.plans == ()
    assert not any(n.status == "forward" or n.role == "forward" for n in nodes)


def test_the_fallback_is_bounded_by_its_depth(tmp_path: Path) -> None:
    one = plan_task(world(tmp_path, "(bright ^id P1)", forward_search_depth=1))
    assert one.status is PlanStatus.NO_PLAN
    two = plan_task(world(tmp_path, "(bright ^id P1)", forward_search_depth=2))
    assert two.status is PlanStatus.SOLVED


def test_the_fallback_is_bounded_by_the_motion_plan_budget(tmp_path: Path) -> None:
    result = plan_task(world(tmp_path, "(bright ^id P1)", max_motion_plans=1))
    assert result.status is PlanStatus.NO_PLAN


def test_solutions_are_counted_once_each(tmp_path: Path) -> None:
    both = "(flagged ^id P1) (flagged ^id P2)"
    for guided in (0, 1):
        problem = world(tmp_path, both, max_solutions=2, utility_guided=guided)
        result = plan_task(problem)
        found = signatures(result)
        assert len(found) == 2 and len(set(found)) == 2


def test_only_positive_solutions_stop_the_search(tmp_path: Path) -> None:
    both = "(flagged ^id P1) (flagged ^id P2)"
    honest = plan_task(world(tmp_path, both, cost=-50.0, max_solutions=1))
    eager = plan_task(
        world(tmp_path, both, cost=-50.0, max_solutions=1, positive_solutions=0)
    )
    assert eager.status is PlanStatus.SOLVED and len(eager.plans) == 1
    assert eager.plans[0].utility < 0 and eager.plans[0].negative_states > 0
    # no plan is positive, so the search goes on to the other order, and
    # still returns the best with its status
    assert honest.status is PlanStatus.SOLVED
    assert len(honest.plans) == 2 and all(p.utility < 0 for p in honest.plans)
    assert signatures(eager)[0] in signatures(honest)


def test_a_plan_says_which_goals_hold_at_its_end(tmp_path: Path) -> None:
    both = "(flagged ^id P1) (flagged ^id P2)"
    result = plan_task(world(tmp_path, both, max_motion_plans=3))
    assert result.status is PlanStatus.PARTIAL
    for plan in result.plans:
        assert len(plan.held) == 1 and len(plan.unmet) == 1
        assert set(plan.held) | set(plan.unmet) == set(plan.root.goals)
        assert plan.undone == () and plan.negative_states == 0


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(
    x=st.sampled_from([-1.0, 0.0, 1.0]),
    p1=st.sampled_from([2.0, 3.0, 5.0]),
    p2=st.sampled_from([-4.0, -2.0]),
    goals=st.sampled_from(
        [
            "(flagged ^id P1) (flagged ^id P2)",
            "(flagged ^id P2) (flagged ^id P1)",
            "(at ^id (R1 P1)) (flagged ^id P2)",
            "(bright ^id P2) (at ^id (R1 P1))",
        ]
    ),
    guided=st.sampled_from([0, 1]),
    fewer=st.integers(1, 3),
    more=st.integers(1, 3),
)
def test_more_solutions_wanted_only_add_plans(
    tmp_path: Path,
    x: float,
    p1: float,
    p2: float,
    goals: str,
    guided: int,
    fewer: int,
    more: int,
) -> None:
    """Raising ``max-solutions`` keeps every plan found with fewer, and the best."""
    low, high = sorted((fewer, fewer + more))

    def run(count: int) -> PlanResult:
        problem = world(
            tmp_path, goals, x, p1=p1, p2=p2, max_solutions=count, utility_guided=guided
        )
        return plan_task(problem)

    small, large = run(low), run(high)
    assert small.limit is None and large.limit is None
    assert set(signatures(small)) <= set(signatures(large))
    if small.plans:
        best = small.plans[0].average_utility
        assert large.plans[0].average_utility >= best
