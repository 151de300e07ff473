"""``pugu lsp`` diagnostics: the codes and places of ``pugu check --json``.

One server (a subprocess spoken to over standard input and output) opens
every shipped file and every golden bad-input file of tests/lang/data/bad
in turn; what it publishes for a file must be what ``pugu check --json
FILE`` reports in that file, with the end of each span, plus the errors in
the files it names, shown at the ``:knowledge`` entry naming them.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from pathlib import Path

import pytest
from helpers import LspClient

from pugu.cli import main
from pugu.cli.check import check_file

pytest.importorskip("pygls")

ROOT = Path(__file__).resolve().parents[2]
DOMAINS = ROOT / "pugu" / "domains"
BAD = ROOT / "tests" / "lang" / "data" / "bad"
SHIPPED = sorted(DOMAINS.rglob("*.pug"))
GOLDEN = sorted(BAD.glob("*.pug"))

Expected = tuple[str, str, tuple[int, int], tuple[int, int] | None]
"""A diagnostic as compared: code, severity, start and end (line, column)."""


@pytest.fixture(scope="module")
def client() -> Iterator[LspClient]:
    server = LspClient(env={**os.environ, "PYTHONPATH": str(ROOT)})
    server.initialize(ROOT)
    yield server
    assert server.stop() == 0
    server.kill()


def checked(path: Path, capsys: pytest.CaptureFixture[str]) -> list[Expected]:
    """What ``pugu check --json PATH`` says in the file, with each span's end.

    Errors in the files it names are expected at the ``:knowledge`` entry,
    which the test finds by the file's text; other files' warnings not at all.
    """
    capsys.readouterr()
    main(["check", "--json", str(path)])
    report = json.loads(capsys.readouterr().out)
    spans = {
        (d.code, d.span.line, d.span.col): d.span
        for d in check_file(str(path)).diagnostics
        if d.span is not None
    }
    found: list[Expected] = []
    for entry in report["diagnostics"]:
        code, severity = entry["code"], entry["severity"]
        if entry["file"] is None:
            found.append((code, severity, (0, 0), (0, 0)))
            continue
        file = Path(entry["file"]).resolve()
        span = spans[(code, entry["line"], entry["column"])]
        if file == path.resolve():
            start = (entry["line"] - 1, entry["column"] - 1)
            found.append((code, severity, start, (span.end_line - 1, span.end_col - 1)))
        elif severity == "error":
            found.append((code, severity, *_entry_naming(path, file)))
    return found


def _entry_naming(path: Path, named: Path) -> tuple[tuple[int, int], tuple[int, int]]:
    """Where the ``:knowledge`` string naming `named` stands in `path`."""
    for number, line in enumerate(path.read_text(encoding="utf-8").split("\n")):
        for word in line.split('"')[1::2]:
            if (path.parent / word).resolve() == named:
                column = line.index(f'"{word}"')
                return (number, column), (number, column + len(word) + 2)
    raise AssertionError(f"{path} names no {named}")


def published(client: LspClient, path: Path) -> list[Expected]:
    """Open `path` in the server, take its diagnostics, close it again."""
    uri = client.open(path)
    params = client.notification("textDocument/publishDiagnostics", uri)
    client.notify("textDocument/didClose", {"textDocument": {"uri": uri}})
    assert params["version"] == 1
    severities = {1: "error", 2: "warning"}
    found: list[Expected] = []
    for d in params["diagnostics"]:
        assert d["source"] == "pugu"
        start, end = d["range"]["start"], d["range"]["end"]
        found.append(
            (
                d["code"],
                severities[d["severity"]],
                (start["line"], start["character"]),
                (end["line"], end["character"]),
            )
        )
    return found


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(DOMAINS)))
def test_shipped_files_get_what_check_gives(
    client: LspClient, path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert published(client, path) == checked(path, capsys)


@pytest.mark.parametrize("path", GOLDEN, ids=lambda p: p.stem)
def test_golden_bad_files_get_what_check_gives(
    client: LspClient, path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    expected = checked(path, capsys)
    assert published(client, path) == expected
    warnings_only = ("warnings-only", "id-count-differs", "misspelt-change")
    if path.stem not in (*warnings_only, "target-variable"):
        assert any(severity == "error" for _, severity, _, _ in expected)


def test_the_golden_files_are_all_there() -> None:
    assert len(SHIPPED) >= 20 and len(GOLDEN) >= 20


def test_an_error_in_a_named_file_shows_at_its_knowledge_entry(
    client: LspClient, tmp_path: Path
) -> None:
    (tmp_path / "broken.pug").write_text("(concepts\n  ((a ^id ?x) :elements", "utf-8")
    problem = tmp_path / "p.pug"
    problem.write_text('(scenario s\n  :knowledge ("broken.pug"))\n', "utf-8")
    uri = client.open(problem)
    params = client.notification("textDocument/publishDiagnostics", uri)
    client.notify("textDocument/didClose", {"textDocument": {"uri": uri}})
    [shown] = params["diagnostics"]
    assert shown["code"] == "E001"
    assert shown["range"] == {
        "start": {"line": 1, "character": 14},
        "end": {"line": 1, "character": 26},
    }
    assert shown["message"].startswith(f"{tmp_path / 'broken.pug'}:2:3: unclosed list")


def test_diagnostics_follow_the_text_as_it_is_typed(
    client: LspClient, tmp_path: Path
) -> None:
    problem = tmp_path / "obstacles.pug"
    text = (DOMAINS / "rover" / "scenarios" / "obstacles.pug").read_text("utf-8")
    problem.write_text(
        text.replace("../rover.pug", str(DOMAINS / "rover" / "rover.pug"))
    )
    uri = client.open(problem)
    assert (
        client.notification("textDocument/publishDiagnostics", uri)["diagnostics"] == []
    )
    typo = problem.read_text("utf-8").replace(
        "(robot-at ^id (R1 O3))", "(robot-a ^id (R1 O3))"
    )
    client.notify(
        "textDocument/didChange",
        {
            "textDocument": {"uri": uri, "version": 2},
            "contentChanges": [{"text": typo}],
        },
    )
    params = client.notification("textDocument/publishDiagnostics", uri)
    assert params["version"] == 2
    [shown] = params["diagnostics"]
    line = next(n for n, t in enumerate(typo.split("\n")) if "robot-a ^id" in t)
    column = typo.split("\n")[line].index("robot-a")
    assert shown["code"] == "E107" and "did you mean robot-at?" in shown["message"]
    assert shown["range"]["start"] == {"line": line, "character": column}
    assert shown["range"]["end"] == {"line": line, "character": column + 7}
    client.notify(
        "textDocument/didSave", {"textDocument": {"uri": uri}}
    )  # saved as typed: still the typo
    assert client.notification("textDocument/publishDiagnostics", uri)["diagnostics"]
    client.notify(
        "textDocument/didChange",
        {
            "textDocument": {"uri": uri, "version": 3},
            "contentChanges": [{"text": problem.read_text("utf-8")}],
        },
    )
    assert (
        client.notification("textDocument/publishDiagnostics", uri)["diagnostics"] == []
    )
    client.notify("textDocument/didClose", {"textDocument": {"uri": uri}})
    cleared = client.notification("textDocument/publishDiagnostics", uri)
    assert cleared["diagnostics"] == []


def test_quick_changes_are_checked_once_typing_pauses(
    client: LspClient, tmp_path: Path
) -> None:
    path = tmp_path / "k.pug"
    path.write_text("(concepts\n  ((a ^id ?x) :elements ((thing ^id ?x))))\n")
    uri = client.open(path)
    client.notification("textDocument/publishDiagnostics", uri)
    text = path.read_text("utf-8")
    for version in range(2, 7):  # five keystrokes, well within the delay
        typed = text.replace("thing", "thing"[: 7 - version] or "t")
        client.notify(
            "textDocument/didChange",
            {
                "textDocument": {"uri": uri, "version": version},
                "contentChanges": [{"text": typed}],
            },
        )
    versions: list[int] = []
    while not versions or versions[-1] != 6:
        versions.append(
            client.notification("textDocument/publishDiagnostics", uri)["version"]
        )
    assert len(versions) < 5  # not one check per keystroke
    client.notify("textDocument/didClose", {"textDocument": {"uri": uri}})


def test_the_generated_golden_file_too_big_gets_what_check_gives(
    client: LspClient, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The golden case made at test time (tests/lang/test_errors.py): one byte
    past the reader's 10 MB, sent whole over the protocol."""
    path = tmp_path / "too-big.pug"
    path.write_text(" " * 10_000_001, encoding="utf-8")
    expected = checked(path, capsys)
    assert [code for code, _, _, _ in expected] == ["E004"]
    assert published(client, path) == expected
