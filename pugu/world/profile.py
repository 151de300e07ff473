"""Noise for any domain: per-attribute deviations a scenario declares.

A problem file's ``:noise ((TYPE ^ATTRIBUTE DEVIATION ...) ...)`` gives
standard deviations: on a control attribute (one its ``:controls`` declare)
the relative deviation of each value the world executes (0.02: 2%, as the
rover's ``act``), on any other attribute the deviation of its perceived
value, in the attribute's own units. ``--noise X`` scales the declared
profile; a scenario that declares none gets the documented default's
actuation noise (``act``, 2%) on every control and no perception noise.
``--noise act=A,dist=D,angle=G`` names deviations instead: ``A`` on every
control, ``D`` on every ``^distance`` and ``G`` on every ``^angle``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pugu.kb.load import Problem
from pugu.lang.syntax import ScenarioDef
from pugu.world.noise import DEFAULT, Noise

KindAttr = tuple[str, str]
"""An entity type and one of its attributes: ``("robot", "battery")``."""


@dataclass(frozen=True, slots=True)
class Profile:
    """Standard deviations by entity type and attribute."""

    perceive: dict[KindAttr, float] = field(default_factory=dict)
    """Absolute deviation of a perceived attribute, in its units."""
    act: dict[KindAttr, float] = field(default_factory=dict)
    """Relative deviation of an executed control value."""

    def scaled(self, factor: float) -> Profile:
        """This profile with every deviation multiplied by `factor`."""
        return Profile(
            {k: v * factor for k, v in self.perceive.items()},
            {k: v * factor for k, v in self.act.items()},
        )

    @property
    def silent(self) -> bool:
        """Whether no deviation is positive (nothing is ever drawn)."""
        return not any(v > 0.0 for v in (*self.perceive.values(), *self.act.values()))


def scenario_of(problem: Problem) -> ScenarioDef | None:
    """The problem file's ``(scenario ...)`` form, if it was read from one."""
    return problem.files[-1].document.scenario if problem.files else None


def declared_profile(problem: Problem) -> Profile:
    """The scenario's ``:noise``, or the default's actuation noise on every control."""
    scenario = scenario_of(problem)
    controls = {(c.kind, c.attr) for c in problem.controls}
    entries = scenario.noise if scenario is not None else ()
    if not entries:
        return Profile({}, dict.fromkeys(sorted(controls), DEFAULT.act))
    perceive: dict[KindAttr, float] = {}
    act: dict[KindAttr, float] = {}
    for entry in entries:
        key = (entry.kind, entry.attr)
        (act if key in controls else perceive)[key] = entry.value
    return Profile(perceive, act)


def profile_for(problem: Problem, noise: Noise, text: str | None = None) -> Profile:
    """The profile a ``--noise`` value (`text`, parsed as `noise`) gives `problem`.

    A scale (``--noise 2``) scales the declared profile; named deviations
    (``act=...,dist=...,angle=...``) replace it; no noise is no noise.
    Without `text`, a `noise` that is the default scaled is taken as a scale.
    """
    if noise == Noise():
        return Profile()
    scale = noise.act / DEFAULT.act
    if text is None:
        if noise == DEFAULT.scaled(scale):
            return declared_profile(problem).scaled(scale)
    elif "=" not in text:
        return declared_profile(problem).scaled(scale)
    controls = sorted({(c.kind, c.attr) for c in problem.controls})
    perceive: dict[KindAttr, float] = {}
    for percept in problem.percepts:
        for attr, deviation in (("distance", noise.dist), ("angle", noise.angle)):
            if deviation > 0.0 and any(a == attr for a, _ in percept.attrs):
                perceive[(percept.kind, attr)] = deviation
    return Profile(perceive, dict.fromkeys(controls, noise.act))
