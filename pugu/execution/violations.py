"""Violations: episodes of a constraint broken in the world's true state.

The language's definition (docs/language.md): a maintenance motive is a
constraint unless it is written ``:violation nil``; it is violated in a
state where it scores a negative utility. A violation is an episode: each
cycle the true state (the world's `true_state`, with the agent's beliefs
inferred from it) is scored, and a constraint instance (a motive's belief
key) counts once when it starts to be violated, not again while it stays
so. Execution counts them (`Execution.violations`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pugu.inference import infer
from pugu.kb.load import Problem
from pugu.mind.beliefs import BeliefKey
from pugu.mind.state import Percepts
from pugu.utility import score_state


def constraint_names(problem: Problem) -> frozenset[str]:
    """The names of the motives whose negative utility is a violation."""
    return frozenset(m.name for m in problem.kb.motives if m.form.is_constraint)


@dataclass(slots=True)
class Violations:
    """Violation episodes so far, and the constraint instances violated now."""

    constraints: frozenset[str]
    episodes: int = 0
    now: frozenset[BeliefKey] = field(default=frozenset())

    @staticmethod
    def of(problem: Problem) -> Violations:
        """No violation yet, for `problem`'s constraints."""
        return Violations(constraint_names(problem))

    def update(self, problem: Problem, truth: Percepts) -> None:
        """Score the true state; count the constraint instances newly violated."""
        if not self.constraints:
            return
        state = infer(problem.kb, truth, problem.settings)
        threshold = problem.settings.satisfaction_threshold
        events = score_state(problem.kb, state, 0, threshold, frozenset(), set())
        broken = frozenset(
            e.key for e in events if e.value < 0 and e.motive in self.constraints
        )
        self.episodes += len(broken - self.now)
        self.now = broken
