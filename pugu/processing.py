"""State processing (paper 4.3): controls from intentions, effects from processes.

For each intention whose conditions and tests hold in the current state,
``$MISMATCH`` is one minus the veracity of its target (one minus that of
``(not X)``, that is the veracity of X, for a negated target) and its
``:control`` expressions give values for control attributes (a PID skill's
integral and derivative terms added, from what the state remembers of the
cycle before: `pugu.pid`). Values for the
same entity attribute are summed, then clamped to that attribute's cap
range; every declared control attribute not driven this cycle is 0. Then
every matching process gives changes (deltas), summed per entity and
attribute, and added to the percepts.

Skills and processes are matched by `pugu.match.match_rule`: this is the
reference. A simulation the fast tier runs does the same in its generated
loop (`pugu.fast.loop`), with the same results (`pugu.cycle.cycles` is the
door).

Entry points: `initial_percepts`, `compute_controls`, `write_controls`,
`process_changes`, `apply_changes`, and `Processing` (the same, prepared once
for a problem and a set of intentions, as a simulation uses them).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence

from pugu.errors import PugEvaluationError
from pugu.kb.load import Problem
from pugu.kb.model import Skill, Update
from pugu.lang.syntax import ControlSpec, Value
from pugu.match import Env, Scene, ground_ids, match_rule, pattern_veracity
from pugu.mind.beliefs import Percept
from pugu.mind.intentions import Intention, bind_skill
from pugu.mind.pid import Memory, PidTerms, recalled
from pugu.mind.semantics import added, capped, mismatch
from pugu.mind.state import EntityAttr as EntityAttr  # re-exported: engines use it
from pugu.mind.state import Percepts, State
from pugu.mind.steps import ActiveIntention as ActiveIntention  # engines use it here
from pugu.mind.steps import Caps, Found
from pugu.pid import pid_values
from pugu.records import record
from pugu.sampling import Sampler


def initial_percepts(problem: Problem) -> Percepts:
    """The scenario's percepts, with every declared control attribute at 0 if unset."""
    caps = _caps_by_kind(problem.controls)
    made = []
    for percept in problem.percepts:
        values: dict[str, Value] = dict.fromkeys(caps.get(percept.kind, {}), 0.0)
        values.update(percept.attrs)
        made.append(Percept.make(percept.kind, percept.ident, values))
    return Percepts.of(made)


def _caps_by_kind(controls: Iterable[ControlSpec]) -> dict[str, dict[str, ControlSpec]]:
    table: dict[str, dict[str, ControlSpec]] = {}
    for spec in controls:
        table.setdefault(spec.kind, {})[spec.attr] = spec
    return table


@record
class Processing:
    """State processing prepared for one problem and one set of intentions."""

    problem: Problem
    skills: tuple[tuple[Intention, Skill], ...]  # the intentions whose skill exists
    caps: Caps
    sampler: Sampler | None = None
    """For a sampled run: distributions draw and written controls get noise."""

    @staticmethod
    def of(
        problem: Problem,
        intentions: Sequence[Intention] = (),
        sampler: Sampler | None = None,
    ) -> Processing:
        """Skills looked up and control caps arranged by entity type, once."""
        skills: list[tuple[Intention, Skill]] = []
        for intention in intentions:
            skill = problem.kb.skill(intention.skill)
            if skill is not None:
                skills.append((intention, skill))
        caps = tuple(
            (kind, tuple((a, s.low, s.high) for a, s in sorted(specs.items())))
            for kind, specs in sorted(_caps_by_kind(problem.controls).items())
        )
        return Processing(problem, tuple(skills), caps, sampler)

    def controls(
        self, state: State
    ) -> tuple[dict[EntityAttr, float], tuple[ActiveIntention, ...]]:
        """Summed (uncapped) control values and the intentions that applied."""
        scene = Scene(
            state.percepts, state.beliefs, self.problem.settings.satisfaction_threshold
        )
        sums: dict[EntityAttr, float] = {}
        active: list[ActiveIntention] = []
        for intention, skill in self.skills:
            applied = _skill_by_matching(
                skill, scene, intention, state.memory, self.sampler
            )
            if applied is not None:
                add_controls(intention, applied[0], sums, active, applied[1])
        return sums, tuple(active)

    def write(
        self, percepts: Percepts, sums: Mapping[EntityAttr, float]
    ) -> tuple[Percepts, dict[EntityAttr, float]]:
        """Capped controls written in, and the values written.

        Every declared control attribute of every entity of its type is
        written: the summed value clamped to its cap range, 0 when nothing
        drove it. A value for an undeclared attribute is written uncapped.
        """
        values = self.capped(percepts, sums)
        for entity_attr, value in sums.items():
            values.setdefault(entity_attr, value)  # undeclared: no cap
        if self.sampler is not None:
            values = self.sampler.actuated(values)
        return _with_values_checked(percepts, values, add=False), values

    def capped(
        self, percepts: Percepts, sums: Mapping[EntityAttr, float]
    ) -> dict[EntityAttr, float]:
        """The capped value of every declared control attribute, sorted by key."""
        values: dict[EntityAttr, float] = {}
        for kind, specs in self.caps:
            for ident, _ in percepts.rows.get(kind, ()):
                for attr, low, high in specs:
                    key = (kind, ident, attr)
                    values[key] = capped(sums.get(key, 0.0), low, high)
        return values

    def changes(self, percepts: Percepts, state: State) -> dict[EntityAttr, float]:
        """The summed deltas of every matching process instance."""
        threshold = self.problem.settings.satisfaction_threshold
        scene = Scene(percepts, state.beliefs, threshold)
        deltas: dict[EntityAttr, float] = {}
        for process in self.problem.kb.processes:
            for env in match_rule(process.rule, scene):
                updates = _evaluate_updates(process.changes, env, 0.0, self.sampler)
                for entity_attr, value in updates:
                    deltas[entity_attr] = added(deltas.get(entity_attr, 0.0), value)
        return deltas


def add_controls(
    intention: Intention,
    found: Found,
    sums: dict[EntityAttr, float],
    active: list[ActiveIntention],
    pid: PidTerms | None = None,
) -> None:
    """Add an applying intention's control values to `sums`; note it in `active`."""
    mismatch, values = found
    for entity_attr, value in values:
        sums[entity_attr] = added(sums.get(entity_attr, 0.0), value)
    active.append(ActiveIntention(intention, mismatch, values, pid))


def compute_controls(
    problem: Problem,
    state: State,
    intentions: Sequence[Intention],
) -> tuple[dict[EntityAttr, float], tuple[ActiveIntention, ...]]:
    """Summed (uncapped) control values and the intentions that applied."""
    return Processing.of(problem, intentions).controls(state)


def write_controls(
    problem: Problem, percepts: Percepts, sums: Mapping[EntityAttr, float]
) -> tuple[Percepts, dict[EntityAttr, float]]:
    """Percepts with capped controls written in, and the values written."""
    return Processing.of(problem).write(percepts, sums)


def process_changes(
    problem: Problem, percepts: Percepts, state: State
) -> dict[EntityAttr, float]:
    """The summed deltas of every matching process instance."""
    return Processing.of(problem).changes(percepts, state)


def apply_changes(percepts: Percepts, deltas: Mapping[EntityAttr, float]) -> Percepts:
    """Percepts with each delta added to its attribute."""
    return _with_values_checked(percepts, deltas, add=True)


def _skill_by_matching(
    skill: Skill,
    scene: Scene,
    intention: Intention,
    memory: Memory,
    sampler: Sampler | None = None,
) -> tuple[Found, PidTerms | None] | None:
    """The mismatch and controls of the skill's first match (and its PID terms).

    With `sampler`, a distribution in ``:control`` draws (a sampled future).
    """
    env = next(match_rule(skill.rule, scene, bind_skill(skill, intention.args)), None)
    if env is None:
        return None
    ids = ground_ids(skill.target.ids, env)
    assert ids is not None  # targets are bound by the head (checked at load)
    veracity = pattern_veracity(
        (skill.target.predicate, ids), skill.target.negated, scene.beliefs
    )
    found = mismatch(veracity)
    values = tuple(_evaluate_updates(skill.control, env, found, sampler))
    if not skill.pid:
        return (found, values), None
    values, terms = pid_values(
        values,
        _evaluate_updates(skill.integral, env, found),
        _evaluate_updates(skill.derivative, env, found),
        found,
        recalled(memory, intention),
    )
    return (found, values), terms


def _evaluate_updates(
    updates: Iterable[Update],
    env: Env,
    mismatch: float,
    sampler: Sampler | None = None,
) -> list[tuple[EntityAttr, float]]:
    values: list[tuple[EntityAttr, float]] = []
    for update in updates:
        ident = (
            update.ident.const
            if update.ident.var is None
            else env.get(update.ident.var)
        )
        spreads = dict(update.spreads) if sampler is not None else {}
        for attr, evaluator in update.values:
            spread = spreads.get(attr)
            if spread is not None and sampler is not None:
                value: Value | bool = sampler.draw(spread, env, mismatch)
            else:
                value = evaluator(env, mismatch)
            values.append(((update.kind, str(ident), attr), _as_number(value, attr)))
    return values


def _as_number(value: Value | bool, attr: str) -> float:
    if isinstance(value, str):
        raise PugEvaluationError(
            f"^{attr} was given the symbol {value!r}: expected a number"
        )
    return float(value)


def _with_values_checked(
    percepts: Percepts, values: Mapping[EntityAttr, float], *, add: bool
) -> Percepts:
    grouped: dict[tuple[str, str], dict[str, float]] = {}
    for (kind, ident, attr), value in values.items():
        grouped.setdefault((kind, ident), {})[attr] = value
    updated: list[Percept] = []
    for percept in percepts.items:
        changes = grouped.pop((percept.kind, percept.ident), None)
        if changes is None:
            updated.append(percept)
            continue
        updated.append(percept.replaced(_merged(percept, changes, add)))
    if grouped:
        kind, ident = next(iter(sorted(grouped)))
        raise PugEvaluationError(
            f"a control or change names {kind} {ident}, which is "
            "not in the state: expected an existing entity"
        )
    return Percepts.of(updated)


def _merged(
    percept: Percept, changes: Mapping[str, float], add: bool
) -> dict[str, Value]:
    merged: dict[str, Value] = {}
    for attr, value in changes.items():
        if not add:
            merged[attr] = value
            continue
        old = percept.attr(attr)
        if not isinstance(old, float | int):
            what = "has no" if old is None else "has a symbol in"
            raise PugEvaluationError(
                f"a process changes ^{attr} of {percept.kind} {percept.ident}, which "
                f"{what} ^{attr}: expected a numeric attribute"
            )
        merged[attr] = added(old, value)
        if not math.isfinite(float(merged[attr])):
            raise PugEvaluationError(
                f"^{attr} of {percept.ident} became {merged[attr]}"
            )
    return merged
