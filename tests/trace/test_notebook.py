"""Notebook display: HTML and IPython text for states, trajectories and plans."""

from __future__ import annotations

from html.parser import HTMLParser

import pytest

import pugu
from pugu.mind.beliefs import Belief, Percept
from pugu.mind.intentions import Target
from pugu.mind.state import Beliefs, Percepts, State
from pugu.plans import PlanNode, PlanResult, PlanStatus, Role, SearchStats, TaskPlan
from pugu.trace.render import render_plan


class TagChecker(HTMLParser):
    """Checks that every element is closed in order; keeps the text."""

    VOID = frozenset({"br", "hr", "img", "meta", "link", "input", "col", "wbr"})

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.stack: list[str] = []
        self.text: list[str] = []
        self.tags: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.add(tag)
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_endtag(self, tag: str) -> None:
        assert self.stack and self.stack[-1] == tag, (self.stack, tag)
        self.stack.pop()

    def handle_data(self, data: str) -> None:
        self.text.append(data)


def parse(markup: str) -> TagChecker:
    checker = TagChecker()
    checker.feed(markup)
    checker.close()
    assert checker.stack == []
    return checker


class Printer:
    """Stands for IPython's pretty printer: collects what `text` is given."""

    def __init__(self) -> None:
        self.parts: list[str] = []

    def text(self, text: str) -> None:
        self.parts.append(text)


def pretty(obj: object) -> str:
    printer = Printer()
    obj._repr_pretty_(printer, False)  # type: ignore[attr-defined]
    return "".join(printer.parts)


@pytest.fixture(scope="module")
def navigation() -> PlanResult:
    return pugu.plan(pugu.load_scenario("rover/navigation"))


def test_state_html_lists_beliefs_and_percepts() -> None:
    state = pugu.infer(pugu.load_scenario("rover/navigation"))
    page = parse(state._repr_html_())
    text = "".join(page.text)
    assert {"table", "caption", "th", "td", "code"} <= page.tags
    assert "(robot-oblique ^id (R1 O1))" in text and "0.8889" in text
    assert "^angle 60" in text and "^radius 0.4" in text


def test_state_text_marks_satisfied_beliefs() -> None:
    state = pugu.infer(pugu.load_scenario("rover/obstacles"))
    text = pretty(state)
    assert text.startswith("State: 4 percepts, ")
    assert "(robot-oblique ^id (R1 O1))  1.0000  satisfied" in text
    assert "(robot-at ^id (R1 O1))  0.8534  ^distance 2.01556" in text
    assert "(robot ^id R1 ^move-rate 0 ^radius 0.15 ^turn-rate 0)" in text


def test_task_plan_html_nests_subplans_as_table_3(navigation: PlanResult) -> None:
    (plan,) = navigation.plans
    markup = plan._repr_html_()
    page = parse(markup)
    text = " ".join(page.text)
    assert markup.count("<table>") == 2  # the top problem and its down subproblem
    for field in ("Initial", "Goals", "Down", "Before", "Mplan", "After", "Final"):
        assert field in text
    assert "(turn-to-oblique R1 O1)" in text and "33 states, utility 0" in text


def test_task_plan_text_is_the_command_line_table(navigation: PlanResult) -> None:
    (plan,) = navigation.plans
    heading, table = pretty(plan).split("\n", 1)
    assert heading == (
        "Task plan: average utility 0.1020 (utility 10 over 98 states, 2 motion plans)"
    )
    assert table == render_plan(plan, 0.99)


def test_plan_result_html_opens_the_best_plan(navigation: PlanResult) -> None:
    page = parse(navigation._repr_html_())
    assert "details" in page.tags and "summary" in page.tags
    nodes = navigation.stats.nodes
    assert f"status: solved; 1 plan, {nodes} nodes" in "".join(page.text)
    assert navigation._repr_html_().count("<details open>") == 1


def test_plan_result_text_is_what_pugu_plan_prints(navigation: PlanResult) -> None:
    text = pretty(navigation)
    (plan,) = navigation.plans
    assert text.startswith("Plan 1: average utility 0.1020 ")
    assert render_plan(plan, 0.99) in text
    nodes = navigation.stats.nodes
    assert text.endswith(
        f"\n\nstatus: solved; 1 plan, {nodes} nodes, 2 simulations, 98 simulated states"
    )


def test_trajectory_html_and_text_have_one_row_per_step() -> None:
    run = pugu.simulate(
        pugu.load_scenario("rover/navigation"), "(turn-to-oblique R1 O1)"
    )
    markup = run._repr_html_()
    parse(markup)
    assert markup.count("<tr>") == 1 + 33  # the head row, then every step
    assert "satisfied, utility 0" in markup
    lines = pretty(run).splitlines()
    assert len(lines) == 1 + 33
    assert lines[-1].strip().startswith("32: (")


def test_an_empty_result_still_renders() -> None:
    stats = SearchStats(
        nodes=3, simulations=0, simulated_states=0, motion_plans=0, seconds=0.0
    )
    result = PlanResult(status=PlanStatus.NO_PLAN, plans=(), stats=stats)
    assert "status: no_plan; 0 plans" in pretty(result)
    parse(result._repr_html_())


def test_every_name_is_escaped() -> None:
    nasty = "<script>alert('x')</script>&"
    belief = Belief.make("p<em>", (nasty,), {"note": "<i>"}, 1.0)
    percept = Percept.make("robot", nasty, {"label": "x&y<"})
    state = State(Percepts.of([percept]), Beliefs.of({belief.key: belief}))
    node = PlanNode(
        role=Role.TOP,
        initial=state,
        goals=(Target(("p<em>", (nasty,))),),
        down=None,
        motion=None,
        right=None,
        final=state,
    )
    plan = TaskPlan(root=node, utility=0.0, steps=0, complete=False)
    stats = SearchStats(
        nodes=1, simulations=0, simulated_states=0, motion_plans=0, seconds=0.0
    )
    result = PlanResult(status=PlanStatus.PARTIAL, plans=(plan,), stats=stats)
    for markup in (state._repr_html_(), plan._repr_html_(), result._repr_html_()):
        page = parse(markup)
        assert not page.tags & {"script", "em", "i"}
        assert "<script>" not in markup and "<em>" not in markup
        assert "&lt;script&gt;" in markup
        assert nasty in "".join(page.text)
