"""Beyond the four paper scenarios: generated rover layouts, checked by replay.

Each layout is written as a problem file in ``tmp_path`` that names the
shipped ``rover.pug`` by absolute path, and planned with `plan_task`. The best
plan is then checked independently of the planner:

- replay: every motion plan is re-simulated in execution order from the
  initial state (chaining final states and the set of achieved goals); its
  steps, utility, negative-utility events, final state and achieved goals
  must be the ones the plan reports, and it must reach its target; the sums
  must equal the task plan's steps and utility;
- goals: the last final state satisfies every goal of the problem;
- brute force: for each motion plan, the primary intention with every set of
  at most two supporting avoid intentions (avoid-on-left / avoid-on-right on
  distinct obstacles) is simulated from the same start; if one of them
  reaches the target with no negative utility, the planner's motion plan
  must have none either.

The layouts are a fixed table (deterministic):

- navigation: one target at other distances and angles;
- obstacles: two to four obstacles across the straight path to a target 7
  to 8 units ahead, given in world coordinates (x ahead, y left) and turned
  into egocentric distance and angle. They were picked from a seeded sweep of
  random corridor layouts (obstacle radius 0.3 to 0.4, spaced along x),
  keeping those where the brute force finds a collision-free set and driving
  straight collides with at least two obstacles. Outcomes are
  layout-sensitive (rover-domain.md 5.2), so the exact numbers stay here. Two
  of them (pair-repair-*) are cleared only by the two-step search
  (repair-depth 2); with the paper's greedy repair alone they collide;
- delivery: three held sensors to three sites. When every site needs a turn
  first the plan has nine motion plans, so ``max-motion-plans`` is raised
  from the paper's 8 to 12 (and the test shows that 8 is not enough).

Five obstacle layouts (marked ``needs_pair_repair``) defeat the paper's
greedy repair alone: it stops at a colliding plan although a collision-free
set of at most two supporting intentions exists. They pass through the
motion planner's two-step search (repair-depth 2, the default), and a test
checks that they still collide with repair-depth 1.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import pytest

from pugu.domains import DOMAINS_DIR
from pugu.inference import infer
from pugu.kb.load import Problem, load_problem
from pugu.lang.syntax import MotiveKind
from pugu.mind.beliefs import BeliefKey
from pugu.mind.intentions import Intention
from pugu.mind.state import State
from pugu.plans import MotionPlan, PlanStatus, TaskPlan
from pugu.processing import initial_percepts
from pugu.simulation import problem_goals, simulate, trajectory
from pugu.task import plan_task

ROVER = DOMAINS_DIR / "rover" / "rover.pug"
CONTROLS = (
    "((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)) "
    "(sensor ^grip-rate (-1.0 1.0)))"
)
AVOID_SKILLS = ("avoid-on-left", "avoid-on-right")
OBLIQUE_LIMIT = 45.0 + 135.0 * (1.0 - 0.99)  # robot-oblique >= 0.99 up to here
DEFAULT_MOTION_PLANS = 8


class GreedyGap(AssertionError):
    """The planner's motion plan collides though a collision-free set exists."""


@dataclass(frozen=True)
class Layout:
    """One generated scenario: percepts, goals and settings as problem text."""

    name: str
    kind: str  # navigation, obstacles or delivery
    objects: tuple[str, ...]
    goals: tuple[str, ...]
    settings: str = ""
    obstacles: tuple[str, ...] = ()
    primaries: tuple[str, ...] = ()  # expected primary skills, if checked
    raised_limit: bool = False  # needs more than the paper's 8 motion plans
    needs_pair_repair: bool = False  # collides with repair-depth 1

    def text(self) -> str:
        percepts = "\n             ".join(
            ("(robot ^id R1 ^radius 0.15)", *self.objects)
        )
        settings = f"\n  :settings {self.settings}" if self.settings else ""
        return (
            f"(scenario {self.name}\n"
            f'  :knowledge ("{ROVER.as_posix()}")\n'
            f"  :percepts ({percepts})\n"
            f"  :controls {CONTROLS}\n"
            f"  :goals ({' '.join(self.goals)}){settings})\n"
        )


def target(ident: str, distance: float, angle: float, radius: float = 0.4) -> str:
    return (
        f"(object ^id {ident} ^type target ^distance {distance!r} "
        f"^angle {angle!r} ^radius {radius!r})"
    )


def polar(x: float, y: float) -> tuple[float, float]:
    """World (x ahead, y left) to egocentric (distance, angle in degrees)."""
    return math.hypot(x, y), math.degrees(math.atan2(y, x))


def navigation(distance: float, angle: float) -> Layout:
    turn = abs(angle) > OBLIQUE_LIMIT
    return Layout(
        name=f"nav-{distance:g}-at-{angle:g}",
        kind="navigation",
        objects=(target("O1", distance, angle),),
        goals=("(robot-at ^id (R1 O1))",),
        primaries=("turn-to-oblique", "move-to") if turn else ("move-to",),
    )


def obstacles(
    name: str,
    world: Sequence[tuple[float, float, float]],
    goal: tuple[float, float],
) -> Layout:
    objects: list[str] = []
    idents: list[str] = []
    for number, (x, y, radius) in enumerate(world, 1):
        distance, angle = polar(x, y)
        idents.append(f"O{number}")
        objects.append(
            f"(object ^id O{number} ^type obstacle ^distance {distance!r} "
            f"^angle {angle!r} ^radius {radius!r})"
        )
    site = f"O{len(world) + 1}"
    objects.append(target(site, *polar(*goal)))
    return Layout(
        name=name,
        kind="obstacles",
        objects=tuple(objects),
        goals=(f"(robot-at ^id (R1 {site}))",),
        obstacles=tuple(idents),
        primaries=("move-to",),
    )


def pair_repair(
    name: str,
    world: Sequence[tuple[float, float, float]],
    goal: tuple[float, float],
) -> Layout:
    """An obstacle layout that the paper's one-step greedy repair cannot clear."""
    return dataclasses.replace(obstacles(name, world, goal), needs_pair_repair=True)


def delivery(
    name: str, sites: Sequence[tuple[float, float]], raised_limit: bool
) -> Layout:
    numbers = range(1, len(sites) + 1)
    objects = [target(f"O{i}", d, a) for i, (d, a) in zip(numbers, sites, strict=True)]
    objects += [
        f"(sensor ^id S{i} ^distance 0.0 ^angle 0.0 ^radius 0.05 ^held 1.0)"
        for i in numbers
    ]
    limit = "(max-motion-plans 12) " if raised_limit else ""
    return Layout(
        name=name,
        kind="delivery",
        objects=tuple(objects),
        goals=tuple(f"(sensor-at ^id (S{i} O{i}))" for i in numbers),
        settings=f"({limit}(max-solutions 1))",
        raised_limit=raised_limit,
    )


NAVIGATION = [
    navigation(2.5, 70.0),
    navigation(4.0, -100.0),
    navigation(6.0, 20.0),
    navigation(1.5, -50.0),
    navigation(9.0, 160.0),
    navigation(11.0, -5.0),  # beyond robot-at's 10-unit range at the start
    navigation(0.8, 120.0),
]

OBSTACLES = [
    obstacles("zigzag-2a", [(2.67, 0.39, 0.31), (4.59, -0.40, 0.30)], (7.87, 0.06)),
    obstacles("zigzag-2b", [(1.92, -0.37, 0.31), (4.32, 0.43, 0.31)], (7.38, 0.29)),
    obstacles(
        "three-a",
        [(2.10, 0.29, 0.31), (3.90, -0.33, 0.38), (5.44, 0.32, 0.33)],
        (7.86, -0.21),
    ),
    obstacles(
        "three-b",
        [(1.82, 0.20, 0.40), (3.53, -0.11, 0.32), (4.87, 0.48, 0.38)],
        (7.49, -0.28),
    ),
    obstacles(
        "four-a",
        [
            (1.90, 0.39, 0.36),
            (3.14, -0.04, 0.33),
            (4.07, 0.33, 0.30),
            (5.0, -0.41, 0.31),
        ],
        (7.22, -0.25),
    ),
    obstacles(
        "four-b",
        [
            (1.96, -0.32, 0.32),
            (3.03, -0.14, 0.38),
            (4.13, 0.25, 0.31),
            (5.49, -0.16, 0.32),
        ],
        (7.87, -0.02),
    ),
    # No single avoid intention improves on the bare run here; these need the
    # two-step repair (setting repair-depth 2, the default).
    pair_repair(
        "pair-repair-a",
        [(2.18, -0.42, 0.31), (3.44, 0.24, 0.33), (5.12, -0.49, 0.31)],
        (7.77, 0.07),
    ),
    pair_repair(
        "pair-repair-b",
        [(2.12, 0.35, 0.35), (3.48, 0.46, 0.37), (5.13, -0.41, 0.39)],
        (7.63, 0.27),
    ),
    # Greedy repair stops at a colliding plan here (it picks an avoid that
    # leaves a small overlap and may not add the opposite side, or it only
    # tries the earliest source); the two-step search finds a clean pair.
    pair_repair(
        "gap-side-locked",
        [(2.17, 0.02, 0.34), (4.33, -0.44, 0.33)],
        (7.75, -0.05),
    ),
    pair_repair(
        "gap-side-locked-3",
        [(2.27, -0.19, 0.33), (3.25, -0.19, 0.35), (5.02, -0.14, 0.37)],
        (7.53, -0.21),
    ),
    pair_repair(
        "gap-earliest-source",
        [
            (1.84, 0.23, 0.31),
            (3.02, -0.25, 0.32),
            (4.05, -0.06, 0.34),
            (5.01, 0.03, 0.32),
        ],
        (7.36, 0.07),
    ),
]

DELIVERY = [
    delivery("deliver-3-first-ahead", [(2.0, 30.0), (3.5, -60.0), (5.0, 100.0)], False),
    delivery("deliver-3-all-turn-a", [(2.0, 60.0), (3.0, -120.0), (4.0, 150.0)], True),
    delivery("deliver-3-all-turn-b", [(3.0, -70.0), (2.5, 80.0), (4.0, 170.0)], True),
]

CASES = [
    *(pytest.param(layout, id=layout.name) for layout in NAVIGATION + OBSTACLES),
    *(pytest.param(layout, id=layout.name) for layout in DELIVERY),
]


def load(
    layout: Layout, folder: Path, overrides: Sequence[tuple[str, float]] = ()
) -> Problem:
    path = folder / f"{layout.name}.pug"
    path.write_text(layout.text(), encoding="utf-8")
    return load_problem(path, overrides)


def initial_state(problem: Problem) -> State:
    return infer(problem.kb, initial_percepts(problem), problem.settings)


def replay(problem: Problem, plan: TaskPlan) -> State:
    """Re-simulate `plan` from the initial state; check what each part reports."""
    threshold = problem.settings.satisfaction_threshold
    state = initial_state(problem)
    achieved: frozenset[BeliefKey] = frozenset()
    total_steps = 0
    total_utility = 0.0
    for motion in plan.motion_plans:
        assert motion.start.percepts == state.percepts
        assert motion.achieved_before == achieved
        steps = list(
            trajectory(
                problem, state.percepts, motion.intentions, motion.target, achieved
            )
        )
        events = [event for step in steps for event in step.utilities]
        utility = sum(event.value for event in events)
        final = steps[-1].state
        assert len(steps) == motion.steps
        assert utility == pytest.approx(motion.utility, abs=1e-9)
        assert tuple(e for e in events if e.value < 0) == motion.negative
        assert final.satisfied(motion.target.key, threshold, motion.target.negated)
        assert final.percepts == motion.final.percepts
        achieved = achieved | {
            e.key for e in events if e.kind is MotiveKind.ACHIEVEMENT
        }
        assert achieved == motion.achieved_after
        total_steps += len(steps)
        total_utility += utility
        state = final
    assert total_steps == plan.steps
    assert total_utility == pytest.approx(plan.utility, abs=1e-9)
    return state


def avoid_sets(problem: Problem, layout: Layout) -> list[tuple[Intention, ...]]:
    """Every set of at most two avoid intentions on distinct obstacles."""

    def order(intention: Intention) -> tuple[int, tuple[str, ...]]:
        skill = problem.kb.skill(intention.skill)
        assert skill is not None
        return (skill.rule.order, intention.args)

    sets: list[tuple[Intention, ...]] = []
    for size in range(3):
        for chosen in itertools.combinations(layout.obstacles, size):
            for sides in itertools.product(AVOID_SKILLS, repeat=size):
                made = [
                    Intention(skill, ("R1", o))
                    for skill, o in zip(sides, chosen, strict=True)
                ]
                sets.append(tuple(sorted(made, key=order)))
    return sets


def collision_free(
    problem: Problem, layout: Layout, motion: MotionPlan
) -> list[tuple[Intention, ...]]:
    """The brute-force supporting sets that reach the target with no penalty."""
    found: list[tuple[Intention, ...]] = []
    for supporting in avoid_sets(problem, layout):
        run = simulate(
            problem,
            motion.start.percepts,
            (motion.primary, *supporting),
            motion.target,
            motion.achieved_before,
        )
        if run.satisfied and not run.negative:
            found.append(supporting)
    return found


def test_catalogue_meets_the_acceptance_counts() -> None:
    layouts = [*NAVIGATION, *OBSTACLES, *DELIVERY]
    assert len(layouts) >= 10
    assert len(NAVIGATION) >= 4 and len(OBSTACLES) >= 4 and len(DELIVERY) >= 2
    for layout in OBSTACLES:
        assert 2 <= len(layout.obstacles) <= 4
    assert len({layout.name for layout in layouts}) == len(layouts)
    assert all(len(layout.goals) == 3 for layout in DELIVERY)


@pytest.mark.parametrize("layout", CASES)
def test_generated_layout(layout: Layout, tmp_path: Path) -> None:
    problem = load(layout, tmp_path)
    result = plan_task(problem)
    assert result.status is PlanStatus.SOLVED, result
    best = result.plans[0]
    assert best.complete

    final = replay(problem, best)
    threshold = problem.settings.satisfaction_threshold
    for goal in problem_goals(problem):
        assert final.satisfied(goal.key, threshold, goal.negated), goal.text()

    motions = best.motion_plans
    if layout.primaries:
        assert tuple(m.primary.skill for m in motions) == layout.primaries
    if layout.kind == "delivery":
        deposits = {m.primary for m in motions if m.primary.skill == "deposit"}
        expected = {
            Intention("deposit", ("R1", f"S{i}", f"O{i}"))
            for i in range(1, len(layout.goals) + 1)
        }
        assert deposits == expected
        assert (len(motions) > DEFAULT_MOTION_PLANS) == layout.raised_limit
    if layout.kind == "obstacles":
        # Across the path: driving straight at the target collides.
        straight = simulate(
            problem,
            motions[0].start.percepts,
            (motions[0].primary,),
            motions[0].target,
        )
        assert len({e.key for e in straight.negative}) >= 2

    for motion in motions:
        clean = collision_free(problem, layout, motion)
        if layout.kind == "obstacles":
            assert clean, "layout kept only when the brute force can solve it"
        if clean and motion.negative:
            raise GreedyGap(
                f"planner: {[i.text() for i in motion.intentions]} with utility "
                f"{motion.utility} ({len(motion.negative)} penalties); brute force "
                f"collision-free: {[[i.text() for i in s] for s in clean]}"
            )


@pytest.mark.parametrize(
    "layout",
    [pytest.param(d, id=d.name) for d in DELIVERY if d.raised_limit],
)
def test_paper_limit_is_too_small_for_three_turning_deliveries(
    layout: Layout, tmp_path: Path
) -> None:
    problem = load(layout, tmp_path, [("max-motion-plans", DEFAULT_MOTION_PLANS)])
    result = plan_task(problem)
    assert result.status is PlanStatus.PARTIAL
    assert not any(plan.complete for plan in result.plans)


@pytest.mark.parametrize(
    "layout",
    [pytest.param(o, id=o.name) for o in OBSTACLES if o.needs_pair_repair],
)
def test_one_step_repair_collides_where_pairs_do_not(
    layout: Layout, tmp_path: Path
) -> None:
    problem = load(layout, tmp_path, [("repair-depth", 1)])
    result = plan_task(problem)
    assert result.status is PlanStatus.SOLVED
    assert result.plans[0].motion_plans[0].negative
