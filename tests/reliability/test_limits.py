"""Every resource bound: its default, its ``--set`` override, and how a run ends.

A bound ends a run with a resource error (exit 3) or a ``limit_reached``
status, never a RecursionError, a hang or exhausted memory
(docs/reliability.md). Speed is never asserted; pytest-timeout catches hangs.
"""

from __future__ import annotations

import json
import signal
import time
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pugu.cli import main
from pugu.cli.signals import CpuLimitExpired, arm_cpu_limit, stop_signals
from pugu.domains import DOMAINS_DIR
from pugu.errors import PugDefinitionError, PugResourceError, PugScenarioError
from pugu.inference import closure, infer
from pugu.kb.check_graph import components
from pugu.kb.check_index import MAX_SUGGESTION_CANDIDATES, name_span, suggest
from pugu.kb.knowledge_base import compile_knowledge
from pugu.kb.load import load_problem
from pugu.lang.build import build_document
from pugu.lang.reader import read_text
from pugu.lang.span import Source, Span
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.processing import initial_percepts
from pugu.settings import SETTINGS, Settings, apply_settings

ROVER = DOMAINS_DIR / "rover" / "rover.pug"
CONTROLS = ":controls ((robot ^move-rate (-0.5 0.5) ^turn-rate (-15.0 15.0)))"


def scene(folder: Path, objects: list[str], goals: str, name: str = "scene") -> Path:
    """A rover problem file with a robot and the given object percepts."""
    path = folder / f"{name}.pug"
    body = "\n             ".join(objects)
    path.write_text(
        f'(scenario {name}\n  :knowledge ("{ROVER}")\n'
        f"  :percepts ((robot ^id R1 ^radius 0.15)\n             {body})\n"
        f"  {CONTROLS}\n  :goals ({goals}))\n",
        encoding="utf-8",
    )
    return path


def far_scene(folder: Path) -> Path:
    """A target so far away that no simulation reaches it within its limit."""
    target = "(object ^id O1 ^type target ^distance 100000.0 ^angle 0.0 ^radius 0.4)"
    return scene(folder, [target], "(robot-at ^id (R1 O1))", "far")


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    out, err = capsys.readouterr()
    assert "internal error" not in err and "Traceback" not in err
    return code, out, err


def test_every_limit_has_a_documented_default_and_range() -> None:
    docs = (Path(__file__).parents[2] / "docs" / "reliability.md").read_text()
    defaults = Settings()
    for name in (
        "step-limit",
        "node-limit",
        "cpu-limit",
        "max-beliefs",
        "max-entities",
        "max-file-bytes",
        "max-depth",
        "kept-trajectories",
    ):
        spec = SETTINGS[name]
        assert spec.low <= getattr(defaults, spec.attribute) <= spec.high
        assert f"`{name}`" in docs


def test_max_beliefs_stops_inference(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "infer", "rover/obstacles", "--set", "max-beliefs=3")
    assert code == 3
    assert "more than 3 beliefs" in err and "max-beliefs" in err


@pytest.mark.parametrize("rules", [1, 2], ids=["one loop", "two loops"])
def test_max_beliefs_stops_generated_rules_as_the_reference(rules: int) -> None:
    """Rules check the bound before inner loops; a one-loop rule at the end."""
    concepts = ["((seen ^id (?b)) :elements ((blob ^id ?b)))"]
    if rules == 2:
        concepts.append("((pair ^id (?a ?b)) :elements ((blob ^id ?a) (blob ^id ?b)))")
    text = f"(concepts {' '.join(concepts)})"
    kb = compile_knowledge([build_document(read_text(text)).module], {})
    blobs = Percepts.of(Percept.make("blob", f"B{i}", {}) for i in range(6))
    chosen = Settings(max_beliefs=4)
    with pytest.raises(PugResourceError) as reference:
        closure(kb, blobs, chosen)
    with pytest.raises(PugResourceError) as default:
        infer(kb, blobs, chosen)
    assert "more than 4 beliefs" in str(default.value)
    assert str(default.value) == str(reference.value)


def test_step_limit_ends_a_simulation_that_never_reaches_its_target(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = far_scene(tmp_path)
    code, out, _ = run(
        capsys,
        "simulate",
        str(path),
        "--intention",
        "(move-to R1 O1)",
        "--set",
        "step-limit=40",
        "--json",
    )
    data = json.loads(out)
    assert code == 1
    assert data["ending"] == "step_limit" and data["steps"] == 40
    assert not data["satisfied"]


def test_the_default_step_limit_bounds_a_plan_that_cannot_succeed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, out, _ = run(capsys, "plan", str(far_scene(tmp_path)), "--json")
    data = json.loads(out)
    assert code == 1 and data["status"] == "no_plan"
    assert data["stats"]["simulated_states"] <= 500 * data["stats"]["simulations"]


def test_node_limit_ends_planning_with_limit_reached(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(
        capsys, "plan", "rover/selection", "--set", "node-limit=2", "--json"
    )
    data = json.loads(out)
    assert code == 3
    assert data["status"] == "limit_reached" and data["limit"] == "node-limit"
    assert data["stats"]["nodes"] == 2


def test_kept_trajectories_bounds_memory_without_changing_the_plan(
    capsys: pytest.CaptureFixture[str],
) -> None:
    outputs = []
    for kept in ("0", "1", "4", "1000000"):
        code, out, _ = run(
            capsys, "plan", "rover/obstacles", "--set", f"kept-trajectories={kept}"
        )
        assert code == 0
        outputs.append(out)
    assert len(set(outputs)) == 1 and "avoid-on-" in outputs[0]


def test_cpu_limit_ends_planning_with_limit_reached(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, out, _ = run(
        capsys, "plan", "rover/selection", "--set", "cpu-limit=0", "--json"
    )
    data = json.loads(out)
    assert code == 3
    assert data["status"] == "limit_reached" and data["limit"] == "cpu-limit"


def test_a_large_branching_factor_ends_at_the_node_limit(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    objects = [
        f"(object ^id O{i} ^type target ^distance {3.0 + i % 7} ^angle "
        f"{(i * 37) % 160 - 80}.0 ^radius 0.4)"
        for i in range(1, 13)
    ]
    goals = " ".join(f"(robot-at ^id (R1 O{i}))" for i in range(1, 13))
    path = scene(tmp_path, objects, goals, "wide")
    code, out, _ = run(
        capsys,
        "plan",
        str(path),
        "--json",
        "--set",
        "node-limit=25",
        "--set",
        "max-motion-plans=20",
    )
    data = json.loads(out)
    assert code == 3 and data["status"] == "limit_reached"
    assert data["stats"]["nodes"] == 25


def test_max_entities_bounds_a_scenario(capsys: pytest.CaptureFixture[str]) -> None:
    code, _, err = run(capsys, "infer", "rover/obstacles", "--set", "max-entities=3")
    assert code == 3
    assert "4 percepts: expected at most 3 (setting max-entities)" in err


def test_max_file_bytes_bounds_every_file_read(
    capsys: pytest.CaptureFixture[str],
) -> None:
    code, _, err = run(
        capsys, "infer", "rover/obstacles", "--set", "max-file-bytes=2000"
    )
    assert code == 3
    assert "too big: expected at most 2000 bytes (setting max-file-bytes)" in err


def test_max_depth_bounds_nesting(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code, _, err = run(capsys, "infer", "rover/obstacles", "--set", "max-depth=4")
    assert code == 3
    assert "nested too deeply: expected at most 4 levels (setting max-depth)" in err


def _deep(folder: Path, depth: int) -> Path:
    """A concept whose veracity nests to `depth` list levels in all."""
    levels = depth - 3
    expression = "(+ 1.0 " * levels + "1.0" + ")" * levels
    path = folder / "deep.pug"
    path.write_text(
        f"(concepts ((c ^id ?x) :elements ((t ^id ?x)) :veracity {expression}))"
    )
    return path


def test_the_deepest_default_nesting_is_a_diagnostic(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _deep(tmp_path, Settings().max_depth)
    code, out, _ = run(capsys, "check", str(path), "--json")
    codes = {d["code"] for d in json.loads(out)["diagnostics"]}
    assert code == 1 and codes == {"E117"}


def test_the_deepest_allowed_nesting_never_exhausts_the_stack(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    depth = int(SETTINGS["max-depth"].high)
    path = _deep(tmp_path, depth)
    code, _, err = run(capsys, "infer", str(path), f"--set=max-depth={depth}")
    assert code == 2 and "nested" in err and "resource limit" not in err


def test_reading_limits_can_only_be_set_on_the_command_line() -> None:
    with pytest.raises(PugScenarioError, match="only|cannot set it"):
        apply_settings(Settings(), [("max-depth", 10.0, None)], from_file=True)
    assert apply_settings(Settings(), [("max-depth", 10.0, None)]).max_depth == 10
    with pytest.raises(PugScenarioError, match="out of range"):
        apply_settings(Settings(), [("max-depth", 301.0, None)])


def test_a_file_setting_a_reading_limit_is_an_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = scene(tmp_path, [], "(robot-at ^id (R1 O1))")
    text = path.read_text().replace(
        "  :goals", "  :settings ((max-file-bytes 100000000))\n  :goals"
    )
    path.write_text(text)
    code, out, _ = run(capsys, "check", str(path), "--json")
    messages = [d["message"] for d in json.loads(out)["diagnostics"]]
    assert code == 1
    assert any("a file cannot set it" in m for m in messages)


def test_the_cpu_safety_net_stops_a_long_computation(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr("pugu.cli.signals.CPU_GRACE", 0.0)
    started = time.process_time()
    with stop_signals(), pytest.raises(CpuLimitExpired, match="0.2 s"):
        arm_cpu_limit(0.2)
        while time.process_time() - started < 30:
            pass
    assert signal.getitimer(signal.ITIMER_PROF) == (0.0, 0.0)


def test_arming_outside_main_does_nothing() -> None:
    arm_cpu_limit(0.0)
    assert signal.getitimer(signal.ITIMER_PROF) == (0.0, 0.0)


def _pairs_scene(folder: Path, count: int) -> Path:
    """A concept over every triple of objects whose test never holds."""
    knowledge = folder / "pairs-knowledge.pug"
    knowledge.write_text(
        "(concepts ((apart ^id (?a ?b))\n"
        "  :elements ((object ^id ?a ^x ?x) (object ^id ?b ^x ?y)\n"
        "             (object ^id ?c ^x ?z))\n"
        "  :tests ((> (+ ?x ?y ?z) 1e9))))\n"
    )
    objects = " ".join(f"(object ^id O{i} ^x {i}.0)" for i in range(count))
    path = folder / "pairs.pug"
    path.write_text(
        f'(scenario pairs :knowledge ("pairs-knowledge.pug")\n'
        f"  :percepts ({objects})\n  :goals ((apart ^id (O1 O2))))\n"
    )
    return path


@pytest.mark.timeout(60)
def test_cpu_limit_stops_an_inference_that_runs_too_long(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _pairs_scene(tmp_path, 500)
    code, _, err = run(capsys, "infer", str(path), "--set", "cpu-limit=0.1")
    assert code == 3 and "CPU-time limit of 0.1 s reached" in err


@pytest.mark.slow
def test_a_hundred_thousand_entities_load_and_infer_within_the_limits(
    tmp_path: Path,
) -> None:
    objects = [
        f"(object ^id O{i} ^type obstacle ^distance {2 + i % 50}.5 "
        f"^angle {(i * 7) % 180 - 90}.0 ^radius 0.4)"
        for i in range(100_000)
    ]
    path = scene(tmp_path, objects, "(robot-at ^id (R1 O1))", "crowd")
    problem = load_problem(path)
    assert len(problem.percepts) == 100_001
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    assert len(state.beliefs) > 100_000


def test_a_scenario_over_max_entities_is_refused_before_inference(
    tmp_path: Path,
) -> None:
    objects = [f"(object ^id O{i} ^distance 1.0)" for i in range(30)]
    path = scene(tmp_path, objects, "(robot-at ^id (R1 O1))", "crowd")
    with pytest.raises(PugResourceError, match="31 percepts") as caught:
        load_problem(path, [("max-entities", "20")])
    assert caught.value.span is not None and caught.value.span.line > 1


# Regressions: loading a scene of 100,000 entities took more than ten minutes,
# since every diagnostic split the whole file into lines and every percept
# compiled a regular expression to find its name.


def test_a_source_is_split_into_lines_once() -> None:
    source = Source("big.pug", "a\nb\nc")
    assert source.line(2) == "b"
    lines = source._lines
    assert source.line(3) == "c" and source.line(9) == "" and source._lines is lines


@pytest.mark.parametrize(
    ("line", "name", "start", "found"),
    [
        ("(object ^id O1 ^x 1)", "O1", 0, 12),
        ("(object ^id O10 (O1))", "O1", 0, 17),
        ("(O1 O1)", "O1", 2, 4),
        ("xO1 O1x O1", "O1", 0, 8),
        ("?O1 O1", "O1", 0, 4),
        ("O1", "O1", 0, 0),
        ("O2", "O1", 0, -1),
        ("(a ^id b)", "", 0, -1),
    ],
)
def test_a_name_is_found_only_as_a_whole_token(
    line: str, name: str, start: int, found: int
) -> None:
    source = Source("f.pug", line)
    span = name_span(Span(source, 1, start + 1, 1, len(line) + 1), name)
    expected = found + 1 if found >= 0 else start + 1
    assert span.col == expected


def test_many_percepts_are_checked_with_their_own_spans(tmp_path: Path) -> None:
    objects = [f"(object ^id O{i} ^distance 1.0)" for i in range(3000)]
    objects.append("(object ^id O7 ^distance 2.0)")
    path = scene(tmp_path, objects, "(robot-at ^id (R1 O1))", "many")
    with pytest.raises(PugDefinitionError, match="duplicate percept O7") as caught:
        load_problem(path)
    assert caught.value.span is not None
    assert caught.value.span.line == 3004 and caught.value.span.col == 26


GRAPHS = st.dictionaries(
    st.sampled_from("abcdefg"), st.sets(st.sampled_from("abcdefg"), max_size=3)
)


@given(graph=GRAPHS)
def test_components_are_the_sets_of_mutually_reachable_nodes(
    graph: dict[str, set[str]],
) -> None:
    def reach(start: str) -> set[str]:
        seen, todo = set(), [start]
        while todo:
            for child in graph.get(todo.pop(), ()):
                if child not in seen:
                    seen.add(child)
                    todo.append(child)
        return seen | {start}

    groups = components(graph)
    nodes = set(graph) | {c for cs in graph.values() for c in cs}
    assert set(groups) == nodes
    for a in nodes:
        for b in nodes:
            assert (groups[a] == groups[b]) == (b in reach(a) and a in reach(b))


def test_long_chains_of_functions_and_concepts_are_checked(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    count = 3000
    functions = ["((f0 ?x) :value (f2999 ?x))"]
    functions += [f"((f{i} ?x) :value (f{i - 1} ?x))" for i in range(1, count)]
    concepts = [
        "((c0 ^id ?x) :elements ((t ^id ?x)) :conditions ((not (c2999 ^id ?x))))"
    ]
    concepts += [
        f"((c{i} ^id ?x) :elements ((t ^id ?x)) :conditions ((c{i - 1} ^id ?x)))"
        for i in range(1, count)
    ]
    path = tmp_path / "chains.pug"
    path.write_text(
        "(functions\n" + "\n".join(functions) + ")\n"
        "(concepts\n" + "\n".join(concepts) + ")\n"
    )
    code, out, _ = run(capsys, "check", str(path), "--json")
    found = [d["code"] for d in json.loads(out)["diagnostics"]]
    assert code == 1
    assert found.count("E104") == 1 and found.count("E112") == 1


def test_no_near_miss_is_searched_among_too_many_names() -> None:
    few = [f"name{i}" for i in range(MAX_SUGGESTION_CANDIDATES)]
    assert suggest("name7x", few) == " (did you mean name7?)"
    assert suggest("name7x", [*few, "other"]) == ""
