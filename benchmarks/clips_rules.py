"""The rover's six concepts as CLIPS rules, run through clipspy, on the same scenes.

CLIPS (via `clipspy`, the ``bench`` extra) derives ``belief`` facts with the
veracities and attributes pugu's concepts give; each scene's facts are
asserted into a reset environment and the rules run. Results are checked
against pugu's beliefs (the same keys; values equal to 1e-12, as CLIPS's
``deg-rad`` and friends may round differently in the last place).

When clipspy is not installed, `AVAILABLE` is False and the benchmark says
so instead of running.
"""

from __future__ import annotations

import gc
import math
import os
import statistics
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import partial
from typing import Any

from benchmarks import by_hand
from benchmarks.scenes import rover_problem, scene
from benchmarks.timing import Timing, compare
from pugu.inference import infer
from pugu.mind.state import Percepts

try:
    import clips  # type: ignore[import-untyped]
except ImportError:  # pragma: no cover - depends on the environment
    clips = None

AVAILABLE = clips is not None

TEMPLATES = [
    "(deftemplate robot (slot id) (slot radius))",
    "(deftemplate thing (slot id) (slot type) (slot distance) (slot angle)"
    " (slot radius))",
    "(deftemplate sensor (slot id) (slot distance) (slot angle) (slot held))",
    "(deftemplate belief (slot predicate) (multislot ids) (slot veracity)"
    " (slot distance (default none)) (slot angle (default none)))",
    "(deffunction clamp (?v)"
    " (if (> ?v 1.0) then 1.0 else (if (< ?v 0.0) then 0.0 else ?v)))",
]

RULES = [
    """(defrule robot-at
  (robot (id ?r) (radius ?rr)) (thing (id ?o) (distance ?d) (radius ?or))
  =>
  (bind ?b (- ?d (+ ?rr ?or)))
  (bind ?v (clamp (if (> ?b 10.0) then 0.0
                   else (if (= ?b 0.0) then 1.0 else (/ (- 10.0 ?b) 10.0)))))
  (if (> ?v 0.0) then
    (assert (belief (predicate robot-at) (ids ?r ?o) (veracity ?v)
                    (distance ?d)))))""",
    """(defrule robot-oblique
  (robot (id ?r)) (thing (id ?o) (angle ?a))
  =>
  (bind ?v (clamp (if (> ?a 45.0) then (- 1.0 (/ (- ?a 45.0) 135.0))
                   else (if (< ?a -45.0) then (- 1.0 (/ (+ ?a 45.0) -135.0))
                         else 1.0))))
  (if (> ?v 0.0) then
    (assert (belief (predicate robot-oblique) (ids ?r ?o) (veracity ?v)
                    (angle ?a)))))""",
    """(defrule robot-facing
  (robot (id ?r)) (thing (id ?o) (angle ?a))
  =>
  (bind ?v (clamp (- 1.0 (/ (abs ?a) 180.0))))
  (if (> ?v 0.0) then
    (assert (belief (predicate robot-facing) (ids ?r ?o) (veracity ?v)
                    (angle ?a)))))""",
    """(defrule robot-grasping
  (robot (id ?r)) (sensor (id ?s) (held ?h))
  =>
  (bind ?v (clamp ?h))
  (if (> ?v 0.0) then
    (assert (belief (predicate robot-grasping) (ids ?r ?s) (veracity ?v)))))""",
    """(defrule sensor-at
  (sensor (id ?s) (distance ?ds) (angle ?as) (held ?h))
  (thing (id ?o) (type target) (distance ?d) (angle ?a) (radius ?or))
  =>
  (bind ?x (sqrt (max 0.0 (+ (* ?ds ?ds) (* ?d ?d)
                             (* -2.0 ?ds ?d (cos (deg-rad (- ?as ?a))))))))
  (bind ?g (- ?x (+ ?or 0.5)))
  (bind ?v (clamp (* (- 1.0 ?h)
                     (if (<= ?g 0.0) then 1.0
                      else (if (> ?g 10.0) then 0.0 else (/ (- 10.0 ?g) 10.0))))))
  (if (> ?v 0.0) then
    (assert (belief (predicate sensor-at) (ids ?s ?o) (veracity ?v)
                    (distance ?x)))))""",
    """(defrule approaching
  (robot (id ?r) (radius ?rr))
  (thing (id ?o) (type obstacle) (distance ?d&:(< ?d 3.0))
         (angle ?a&:(< (abs ?a) 90.0)) (radius ?or))
  =>
  (bind ?c (+ ?rr ?or 0.1))
  (bind ?b (if (<= ?d ?c) then 90.0 else (rad-deg (asin (/ ?c ?d)))))
  (bind ?v (clamp (if (>= (abs ?a) ?b) then 0.0
                   else (/ (min (+ ?a ?b) (- ?b ?a)) 90.0))))
  (if (> ?v 0.0) then
    (assert (belief (predicate approaching) (ids ?r ?o) (veracity ?v)
                    (angle ?a)))))""",
]


def environment() -> Any:
    """A CLIPS environment with the templates and the six rules."""
    assert clips is not None
    env = clips.Environment()
    for construct in (*TEMPLATES, *RULES):
        env.build(construct)
    return env


def load(env: Any, percepts: Percepts) -> None:
    """Reset `env` and assert the scene's percepts as facts."""
    env.reset()
    for kind, name, names in (
        ("robot", "robot", ("radius",)),
        ("object", "thing", ("type", "distance", "angle", "radius")),  # reserved
        ("sensor", "sensor", ("distance", "angle", "held")),
    ):
        template = env.find_template(name)
        for percept in percepts.of_kind(kind):
            values = {n: _value(percept.table[n]) for n in names}
            template.assert_fact(id=percept.ident, **values)


def _value(value: object) -> object:
    """A percept value for CLIPS: symbols (``target``) as CLIPS symbols."""
    assert clips is not None
    return clips.Symbol(value) if isinstance(value, str) else value


def beliefs(env: Any) -> by_hand.Beliefs:
    """The ``belief`` facts in the hand-written closure's form."""
    found: by_hand.Beliefs = {}
    for fact in env.facts():
        if fact.template.name != "belief":
            continue
        attrs = {n: fact[n] for n in ("distance", "angle") if fact[n] != "none"}
        found[(str(fact["predicate"]), tuple(fact["ids"]))] = (fact["veracity"], attrs)
    return found


def closure(env: Any, percepts: Percepts) -> by_hand.Beliefs:
    """Assert, run and read back: CLIPS's whole closure of one scene."""
    load(env, percepts)
    env.run()
    return beliefs(env)


def same(a: by_hand.Beliefs, b: by_hand.Beliefs) -> bool:
    """The same keys, with veracities and attributes equal to 1e-12."""
    if sorted(a) != sorted(b):
        return False
    for key, (veracity, attrs) in a.items():
        other, others = b[key]
        if not math.isclose(veracity, other, rel_tol=1e-12, abs_tol=1e-12):
            return False
        if sorted(attrs) != sorted(others) or not all(
            math.isclose(attrs[n], others[n], rel_tol=1e-12) for n in attrs
        ):
            return False
    return True


@dataclass(frozen=True, slots=True)
class Row:
    """One scene size: pugu against CLIPS (whole closure, and rules only)."""

    objects: int
    beliefs: int
    timing: Timing
    rules_only: float  # CLIPS seconds for `run` alone, facts already asserted


def run(sizes: tuple[int, ...], rounds: int = 7) -> list[Row]:
    """Check and time every size; empty when clipspy is missing."""
    if not AVAILABLE:
        return []
    problem = rover_problem()
    env = environment()
    rows: list[Row] = []
    for size in sizes:
        percepts = scene(size)
        ours = {
            b.key: (b.veracity, dict(b.attrs))
            for b in infer(problem.kb, percepts, problem.settings).beliefs
        }
        assert same(ours, closure(env, percepts)), f"CLIPS differs at {size}"
        timing = compare(
            [
                ("CLIPS", partial(closure, env, percepts)),
                ("pugu", partial(infer, problem.kb, percepts, problem.settings)),
            ],
            rounds=rounds,
        )
        rows.append(Row(size, len(ours), timing, _rules_only(env, percepts, rounds)))
    with _muted():
        del env
        gc.collect()
    return rows


@contextmanager
def _muted() -> Iterator[None]:
    """Mute the output descriptors while CLIPS destroys an environment.

    After a reset that follows reading facts, CLIPS writes a note about
    memory it still accounts for straight to the output (a clipspy quirk,
    harmless).
    """
    sys.stdout.flush()
    saved = [os.dup(1), os.dup(2)]
    with open(os.devnull, "w") as null:
        os.dup2(null.fileno(), 1)
        os.dup2(null.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            for fd in saved:
                os.close(fd)


def _rules_only(env: Any, percepts: Percepts, rounds: int) -> float:
    samples = []
    for _ in range(rounds):
        load(env, percepts)
        start = time.process_time()
        env.run()
        samples.append(time.process_time() - start)
    return statistics.median(samples)
