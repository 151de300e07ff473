"""A scenario whose deterministic plan is risky: an obstacle just off the path."""

from __future__ import annotations

from pathlib import Path

from pugu.domains import resolve

NOISY = (
    "plan-act-noise=0.02",
    "plan-dist-noise=0.01",
    "plan-angle-noise=0.5",
)
"""``--set`` values giving sampled planning the default world noise (--noise 1)."""


def narrow_scenario(folder: Path) -> Path:
    """A target 6 units ahead and an obstacle whose edge the straight path
    misses by 0.01: no collision in deterministic simulation, a risk in noise."""
    rover = resolve("rover/rover")
    path = folder / "narrow.pug"
    path.write_text(
        f'(scenario narrow :knowledge ("{rover}")\n'
        "  :percepts ((robot ^id R1 ^radius 0.15)\n"
        "             (object ^id O1 ^type obstacle ^distance 2.562 ^angle 12.626\n"
        "                     ^radius 0.4)\n"
        "             (object ^id O2 ^type target ^distance 6.0 ^angle 0.0\n"
        "                     ^radius 0.4))\n"
        "  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))\n"
        "  :goals ((robot-at ^id (R1 O2))))\n"
    )
    return path


def drifting_scenario(folder: Path, drift: str) -> Path:
    """A target 8 units straight ahead whose bearing also changes by `drift`
    each cycle (a process of the problem file's own, such as a distribution)."""
    rover = resolve("rover/rover")
    path = folder / "drifting.pug"
    path.write_text(
        "(processes\n"
        "  ((drift ?o)\n"
        "   :elements ((object ^id ?o ^angle ?a))\n"
        f"   :changes ((object ^id ?o ^angle {drift}))))\n"
        f'(scenario drifting :knowledge ("{rover}")\n'
        "  :percepts ((robot ^id R1 ^radius 0.15)\n"
        "             (object ^id O1 ^type target ^distance 8.0 ^angle 0.0\n"
        "                     ^radius 0.4))\n"
        "  :controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))\n"
        "  :goals ((robot-at ^id (R1 O1))))\n"
    )
    return path


WIDE_SKILL = """(skills
  ((avoid-wide-on-left ?r ?o)
   :elements ((robot ^id ?r ^radius ?rr)
              (object ^id ?o ^type obstacle ^distance ?d ^angle ?a ^radius ?or))
   :tests ((< (abs ?a) 90.0) (< ?d $look-ahead))
   :binds ((?c (+ ?rr ?or $avoid-margin 0.1))
           (?b (if (<= ?d ?c) 90.0 (degrees (asin (/ ?c ?d))))))
   :control ((robot ^id ?r
                    ^turn-rate (* $avoid-gain
                                  (cond ((>= (abs ?a) ?b) 0.0)
                                        (t (/ (min (+ ?a ?b) (- ?b ?a)) 90.0))))))
   :target (not (approaching ^id (?r ?o)))))
"""
"""A second way to pass an obstacle on its left, clearing it by 0.1 more."""


def wide_scenario(folder: Path) -> Path:
    """The paper's obstacle scenario (its margin) with `WIDE_SKILL` besides.

    Without noise both ways past O1 take 86 states, and skill order picks
    the paper's; in sampled futures the paper's touches O1 now and then.
    """
    obstacles = resolve("rover/obstacles").read_text(encoding="utf-8")
    rover = resolve("rover/rover")
    text = obstacles.replace('"../rover.pug"', f'"{rover}"')
    path = folder / "obstacles-wide.pug"
    path.write_text(WIDE_SKILL + text, encoding="utf-8")
    return path
