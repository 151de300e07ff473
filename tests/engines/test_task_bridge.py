"""A forward step inside means-ends analysis (issue 19, item 1).

The line world of the task-planner tests (`helpers.LINE`), with a flag that
makes a place ``bright`` (no skill targets it) and a ``signal`` skill that
needs a bright place. Means-ends analysis retrieves ``signal`` for the goal;
its condition becomes a down subproblem for which nothing is retrieved. There
the search takes one forward step (an intention that applies) and goes on by
means-ends analysis from the state it leads to, so the plan is found inside
the means-ends tree, not by forward chaining over the whole problem.
"""

from __future__ import annotations

from pathlib import Path

from helpers import LINE

import pugu
from pugu.explain.tasks import task_nodes
from pugu.forward import NOTHING_RETRIEVED
from pugu.kb.load import Problem
from pugu.plans import PlanNode, PlanResult, PlanStatus
from pugu.task import BRIDGE, plan_task
from pugu.trace.events import Event, TaskNode
from pugu.trace.tracer import ListTracer

SIGNAL = """
(concepts
  ((bright ^id ?p)
   :elements ((place ^id ?p ^flag ?f))
   :veracity (cond ((>= ?f 1.0) 1.0) (t 0.0)))
  ((signalled ^id ?p)
   :elements ((place ^id ?p ^sign ?s))
   :veracity (cond ((>= ?s 1.0) 1.0) (t 0.0))))
(skills
  ((signal ?r ?p)
   :elements ((robot ^id ?r) (place ^id ?p))
   :conditions ((bright ^id ?p))
   :control ((place ^id ?p ^sign-rate $MISMATCH))
   :target (signalled ^id ?p)))
(processes
  ((sign ?p) :elements ((place ^id ?p ^sign-rate ?u))
   :changes ((place ^id ?p ^sign ?u))))
"""


def signal_world(folder: Path, **overrides: int) -> Problem:
    """The line world where the goal is a signal at P1, which needs P1 bright."""
    text = LINE.format(goals="(signalled ^id P1)", x=0.0, warmth=1.0)
    text = text.replace("^flag 0.0)", "^flag 0.0 ^sign 0.0)")
    text = text.replace(
        "(place ^raise (0.0 1.0))", "(place ^raise (0.0 1.0) ^sign-rate (0.0 1.0))"
    )
    head, scenario = text.split("(scenario line")
    path = folder / "signal.pug"
    path.write_text(head + SIGNAL + "(scenario line" + scenario, encoding="utf-8")
    return pugu.load_scenario(path, **overrides)


def planned(problem: Problem) -> tuple[PlanResult, list[TaskNode]]:
    result, events = traced(problem)
    return result, [e for e in events if isinstance(e, TaskNode)]


def traced(problem: Problem) -> tuple[PlanResult, list[Event]]:
    tracer = ListTracer()
    result = plan_task(problem, tracer)
    return result, list(tracer.events)


def primaries(node: PlanNode) -> list[tuple[str, bool]]:
    """Each motion plan's primary intention, with whether a forward step chose it."""
    found: list[tuple[str, bool]] = []
    if node.down is not None:
        found += primaries(node.down)
    if node.motion is not None:
        found.append((node.motion.primary.text(), node.forward))
    if node.right is not None:
        found += primaries(node.right)
    return found


def test_a_subproblem_with_nothing_retrieved_takes_a_forward_step(
    tmp_path: Path,
) -> None:
    result, nodes = planned(signal_world(tmp_path))
    assert result.status is PlanStatus.SOLVED
    best = result.plans[0]
    assert best.complete and not best.root.forward  # means-ends's own top node
    assert best.root.down is not None  # the condition, solved as a down subproblem
    # both steps towards `bright` are forward steps (nothing is retrieved for
    # it before or after going to P1); `signal` is means-ends analysis's own
    assert primaries(best.root) == [
        ("(go R1 P1)", True),
        ("(raise-flag R1 P1)", True),
        ("(signal R1 P1)", False),
    ]
    bridges = [n for n in nodes if n.status == "forward"]
    assert bridges and all(n.role in {"down", "right"} for n in bridges)
    assert all(n.reason == f"{NOTHING_RETRIEVED}: {BRIDGE}" for n in bridges)
    # the whole-problem fallback was not needed: means-ends found a complete plan
    assert not any(n.role == "top" and n.status == "forward" for n in nodes)


def test_the_forward_steps_are_bounded_by_the_fallback_depth(tmp_path: Path) -> None:
    """Nothing is retrieved for `bright` at P1 either before or after going
    there, so the plan needs two forward steps in a row; at depth 1 only the
    whole-problem fallback (also one step deep) is left, and it fails too."""
    two, _ = planned(signal_world(tmp_path, forward_search_depth=2))
    assert two.status is PlanStatus.SOLVED
    one, _ = planned(signal_world(tmp_path, forward_search_depth=1))
    assert one.status is PlanStatus.NO_PLAN
    off, nodes = planned(signal_world(tmp_path, forward_search_depth=0))
    assert off.status is PlanStatus.NO_PLAN
    assert not any(n.status == "forward" or n.role == "forward" for n in nodes)


def test_explain_says_a_forward_step_applies_rather_than_was_retrieved(
    tmp_path: Path,
) -> None:
    _, events = traced(signal_world(tmp_path))
    down = next(n for n in task_nodes(events) if n.role == "down")
    assert down.forward == (f"{NOTHING_RETRIEVED}: {BRIDGE}",)
    assert down.unretrieved == ("(bright ^id P1)",)
    first = down.candidates[0]
    assert (first.intention, first.goal, first.applies) == (
        "(go R1 P1)",
        "(at ^id (R1 P1))",
        True,
    )
    top = next(n for n in task_nodes(events) if n.role == "top")
    assert [c.applies for c in top.candidates] == [False]  # `signal`, retrieved
