"""`pugu.mind.state`: what a percept set knows about itself."""

from __future__ import annotations

import pickle
from typing import Any

import pytest

from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts


def _percepts(value: Any) -> Percepts:
    robot = Percept.make("robot", "R1", {"radius": 0.15, "colour": "red"})
    other = Percept.make("object", "O1", {"distance": value})
    return Percepts.of([robot, other])


@pytest.mark.parametrize(
    ("value", "plain"),
    [(2.5, True), ("far", True), (-0.0, True), (2, False), (True, False)],
)
def test_a_percept_set_is_plain_when_every_value_is_a_float_or_a_symbol(
    value: Any, plain: bool
) -> None:
    percepts = _percepts(value)
    assert percepts.plain is plain
    assert percepts.plain is plain  # found once, the same after
    assert pickle.loads(pickle.dumps(percepts)).plain is plain
