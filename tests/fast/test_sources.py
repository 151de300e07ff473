"""The fast tier's generated code can be read: `--emit`, linecache, tracebacks."""

from __future__ import annotations

import inspect
import traceback
from pathlib import Path

import pytest

from pugu.cli import main
from pugu.domains import resolve
from pugu.fast import inference as fast
from pugu.fast.compiled import compiled
from pugu.fast.decline import Decline
from pugu.fast.sources import sources
from pugu.kb.knowledge_base import compile_knowledge
from pugu.kb.load import load_problem
from pugu.lang.build import build_document
from pugu.lang.reader import read_text
from pugu.mind.beliefs import Percept
from pugu.mind.state import Percepts
from pugu.settings import Settings


def test_check_emit_writes_every_generated_function(tmp_path: Path) -> None:
    assert main(["check", "rover/obstacles", "--emit", str(tmp_path)]) == 0
    written = sorted(p.name for p in (tmp_path / "obstacles").iterdir())
    assert "simulation-loop.py" in written and "concepts.py" in written
    assert "skill-00-move-to.py" in written
    assert sum(name.startswith("concept-") for name in written) == 6
    for name in written:
        text = (tmp_path / "obstacles" / name).read_text()
        compile(text, name, "exec")  # what was emitted is Python
    loop = (tmp_path / "obstacles" / "simulation-loop.py").read_text()
    assert loop.startswith("def _loop(_g_args):")
    # the rover's rules over objects run on columns in wide scenes
    columns = (tmp_path / "obstacles" / "simulation-loop-columns-object.py").read_text()
    assert "_columns_of(_g_state.percepts, 'object')" in columns
    assert "simulation-loop-columns-robot.py" not in written  # no rule has them last


def test_check_emit_writes_nothing_when_there_are_errors(tmp_path: Path) -> None:
    bad = tmp_path / "bad.pug"
    bad.write_text("(concepts ((c ^id ?a) :elements ((blob ^id ?b))))")
    assert main(["check", str(bad), "--emit", str(tmp_path / "out")]) == 1
    assert not (tmp_path / "out").exists()


def test_generated_sources_are_in_linecache() -> None:
    problem = load_problem(resolve("rover/obstacles"))
    code = compiled(problem.kb)
    binder = code.skill(problem.kb.skills[0])
    assert binder is not None
    assert "def _bind(" in inspect.getsource(binder)
    emitted = sources(problem.kb)
    assert emitted["skill-00-move-to.py"] == inspect.getsource(binder)


def test_a_traceback_through_generated_code_shows_its_lines() -> None:
    text = (
        "(concepts ((c0 ^id ?a) :elements ((blob ^id ?a ^x ?x))"
        " :veracity (/ 1.0 (- ?x ?x))))"
    )
    kb = compile_knowledge([build_document(read_text(text)).module], {})
    scene = Percepts.of([Percept.make("blob", "B1", {"x": 2.0})])
    with pytest.raises(Decline) as declined:
        fast.closure(kb, scene, Settings())
    cause = declined.value.__cause__
    assert cause is not None
    shown = "".join(traceback.format_exception(cause))
    assert '"<pugu concepts (whole) ' in shown  # the fused simple strata
    assert "(1.0 / (" in shown  # the generated line that divided by zero
