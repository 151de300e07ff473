"""The quick check of trace lines accepts only what the trace schema accepts.

`pugu.trace.quick` lets `check_event` skip ``jsonschema`` for lines it
accepts, so it must never accept a line the schema rejects (soundness), and
it should accept every line pugu writes (or explaining a trace is slow
again). Both are checked against ``jsonschema`` itself: on every line of
traces of planning, at every level, and of an execution with a divergence
and a replan, and on seeded mutations of those lines.
"""

from __future__ import annotations

import copy
import json
import random
from collections.abc import Iterator
from typing import Any

import pytest
from jsonschema import Draft202012Validator

from pugu.cli import main
from pugu.trace.quick import acceptor
from pugu.trace.schema import _quick_checks, check_event, trace_schema

REPLACEMENTS: tuple[object, ...] = (None, True, False, 0, 1, -1, 1.0, 2.5, -0.5)
REPLACEMENTS += ("", "x", "R1", [], {}, [1], {"x": 1}, float("nan"), 10**20)


@pytest.fixture(scope="module")
def lines(tmp_path_factory: pytest.TempPathFactory) -> list[dict[str, Any]]:
    """Every line of a few traces that cover every event kind."""
    folder = tmp_path_factory.mktemp("quick")
    runs = [
        ["plan", "rover/obstacles", "--trace-level", "all"],
        ["plan", "vacuum/recharge", "--trace-level", "sim"],
        ["plan", "rover/selection", "--trace-level", "plan"],
        ["run", "rover/navigation", "--surprise", "add:O9:1.5,1.0,0.4@5"],
    ]
    found: list[dict[str, Any]] = []
    for number, args in enumerate(runs):
        path = folder / f"{number}.jsonl"
        assert main([*args, "--trace", str(path)]) == 0
        found += [json.loads(line) for line in path.read_text().splitlines()]
    return found


@pytest.fixture(scope="module")
def schema() -> Draft202012Validator:
    return Draft202012Validator(trace_schema())


def test_every_kind_has_a_quick_check() -> None:
    kinds = trace_schema()["properties"]["event"]["enum"]
    assert sorted(_quick_checks()) == sorted(kinds)


def test_every_line_pugu_writes_is_accepted(
    lines: list[dict[str, Any]], schema: Draft202012Validator
) -> None:
    kinds = {line["event"] for line in lines}
    assert {"state", "executed", "divergence", "replan", "ranking"} <= kinds
    for line in lines:
        assert schema.is_valid(line)
        assert _quick_checks()[line["event"]](line)


def _paths(
    value: object, path: tuple[object, ...] = ()
) -> Iterator[tuple[object, ...]]:
    yield path
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _paths(item, (*path, key))
    elif isinstance(value, list):
        for index, item in enumerate(value[:3]):
            yield from _paths(item, (*path, index))


def _mutations(line: dict[str, Any], rng: random.Random) -> Iterator[object]:
    """The line with one value replaced, one key dropped or one key added."""
    for path in list(_paths(line))[1:]:
        *parents, last = path
        for replacement in rng.sample(REPLACEMENTS, 4):
            changed = copy.deepcopy(line)
            holder: Any = changed
            for step in parents:
                holder = holder[step]
            holder[last] = replacement
            yield changed
            if isinstance(holder, dict):
                dropped = copy.deepcopy(changed)
                target: Any = dropped
                for step in parents:
                    target = target[step]
                del target[last]
                yield dropped
                holder["unknown-field"] = 1
                yield changed


def test_a_mutated_line_is_accepted_only_if_the_schema_accepts_it(
    lines: list[dict[str, Any]], schema: Draft202012Validator
) -> None:
    rng = random.Random(17)
    by_kind: dict[str, list[dict[str, Any]]] = {}
    for line in lines:
        by_kind.setdefault(line["event"], []).append(line)
    checked = 0
    for kind, group in sorted(by_kind.items()):
        quick = _quick_checks()[kind]
        smallest = sorted(group, key=lambda line: len(json.dumps(line)))
        for line in smallest[:2] + rng.sample(group, min(2, len(group))):
            for mutated in _mutations(line, rng):
                checked += 1
                if quick(mutated):
                    assert schema.is_valid(mutated), mutated
    assert checked > 1000


@pytest.mark.parametrize(
    ("sub", "value", "accepted"),
    [
        ({"type": "integer"}, 1.0, False),  # jsonschema decides
        ({"type": "number"}, True, False),
        ({"enum": [1]}, True, False),
        ({"enum": ["a"]}, {}, False),
        ({"const": "a"}, "a", True),
        ({"minimum": 0}, "text", True),  # a bound applies to numbers only
        ({"pattern": "^a"}, "ab", True),
        ({"pattern": "^a"}, "ba", False),
        ({"items": {"type": "string"}}, ["a", 1], False),
        ({"required": ["a"]}, 3, True),
    ],
)
def test_keywords(sub: dict[str, Any], value: object, accepted: bool) -> None:
    check = acceptor(sub)
    assert check is not None and check(value) is accepted
    assert not accepted or Draft202012Validator(sub).is_valid(value)


def test_an_unknown_keyword_leaves_the_decision_to_jsonschema() -> None:
    assert acceptor({"type": "string", "format": "date"}) is None
    assert acceptor({"properties": {"a": {"oneOf": []}}}) is None


def test_a_rejected_line_is_still_worded_by_jsonschema() -> None:
    assert check_event({"event": "state", "step": -1}) is not None
