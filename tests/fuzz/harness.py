"""The fuzzing harness: seeds, mutations and targets shared by tests and campaigns.

Seeds are the shipped rover files: each scenario with its knowledge file
inlined (one self-contained problem text), the knowledge file alone, and
each top-level form and rule on its own (small inputs). A `Mutation` edits
the tokens of a seed: deletes, duplicates or swaps tokens, adds a stray
parenthesis, random unicode, a huge or non-finite number, a very long atom,
or drops an ``^attribute value`` pair (a percept missing an attribute).

The targets run one path of pugu on a text and let exceptions through; the
property every caller asserts is that the only exception is a `PugError`:

- `read_target`: the reader;
- `check_target`: reader, builder and checker (with the rover knowledge when
  the text is a bare scenario);
- `engine_target`: all of that, then compiling, inference, one simulation
  and task planning under small limits, with every result turned into JSON
  (``allow_nan=False``);
- `cli_target`: the ``pugu`` command itself on a file (no internal error,
  no traceback, JSON output that parses).

The hypothesis tests in this folder and the campaign scripts in ``fuzz/``
draw mutations from the same `OPS`.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import io
import json
import random
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from pugu.domains import DOMAINS_DIR
from pugu.errors import PugError
from pugu.infer import infer
from pugu.kb.check import check_documents
from pugu.kb.load import LoadedFile, Problem, problem_of
from pugu.lang.build import Document, build_document
from pugu.lang.reader import read
from pugu.lang.sexpr import SList
from pugu.lang.span import Source, Span
from pugu.mind.intentions import parse_intention, target_of
from pugu.mind.state import State
from pugu.processing import initial_percepts
from pugu.simulate import simulate
from pugu.task import plan_task
from pugu.trace.tracer import ListTracer

ROVER = DOMAINS_DIR / "rover" / "rover.pug"
SCENARIOS = sorted((DOMAINS_DIR / "rover" / "scenarios").glob("*.pug"))
KNOWLEDGE_LINE = re.compile(r':knowledge \("[^"]*"\)')
TOKEN = re.compile(r'\(|\)|"[^"\n]*"|;[^\n]*|[^\s();"]+|\s+')

ENGINE_SETTINGS: tuple[tuple[str, str], ...] = (
    ("step-limit", "40"),
    ("node-limit", "12"),
    ("max-solutions", "1"),
    ("max-supporting-intentions", "2"),
    ("cpu-limit", "5"),
)
"""Small limits so that one mutated input stays cheap in the engines."""

INTENTIONS = ("(move-to R1 O1)", "(turn-to-oblique R1 O1)", "(move-to R1 O3)")

HUGE = ("1e308", "-1e308", "1e309", "9" * 64, "1e-320", "-0.0", "0", "1e200")
NONFINITE = ("nan", "inf", "-inf", "NaN", "+inf", "Infinity", "1e999", "-nan")
WEIRD = ("?", "^", ":", "$", '"', "(", ")", "'", "#", "\\", "\x00", "\ufeff")


def rover_text() -> str:
    """The knowledge file's text."""
    return ROVER.read_text(encoding="utf-8")


def inline(scenario: str) -> str:
    """A scenario file made self-contained: its knowledge file prepended."""
    return rover_text() + "\n" + KNOWLEDGE_LINE.sub("", scenario)


def _cut(lines: Sequence[str], span: Span) -> str:
    """The text a span covers."""
    if span.line == span.end_line:
        return lines[span.line - 1][span.col - 1 : span.end_col - 1]
    head = lines[span.line - 1][span.col - 1 :]
    tail = lines[span.end_line - 1][: span.end_col - 1]
    return "\n".join([head, *lines[span.line : span.end_line - 1], tail])


def _forms(text: str) -> list[str]:
    """Each top-level form of `text`, and each rule alone in its section."""
    lines = text.split("\n")
    found: list[str] = []
    for form in read(Source("<seed>", text)).forms:
        found.append(_cut(lines, form.span))
        if isinstance(form, SList) and form.items:
            section = _cut(lines, form.items[0].span)
            for item in form.items[1:]:
                found.append(f"({section}\n {_cut(lines, item.span)})")
    return found


@dataclass(frozen=True, slots=True)
class Seed:
    """A starting text and how it is read: alone, or with the rover knowledge."""

    name: str
    text: str
    with_knowledge: bool


def seeds() -> list[Seed]:
    """Every seed, small ones (single forms) last."""
    out = [Seed("rover", rover_text(), False)]
    for path in SCENARIOS:
        scenario = path.read_text(encoding="utf-8")
        out.append(Seed(f"{path.stem}+rover", inline(scenario), False))
        out.append(Seed(path.stem, KNOWLEDGE_LINE.sub("", scenario), True))
    for index, form in enumerate(_forms(rover_text())):
        out.append(Seed(f"rover-form-{index}", form, False))
    return out


@dataclass(frozen=True, slots=True)
class Mutation:
    """One edit of a token list: `op` at token `at` (and `other`), with `payload`."""

    op: str
    at: int
    other: int = 0
    payload: str = ""


GENTLE_OPS = (
    "delete-atom",
    "duplicate-atom",
    "swap-atoms",
    "replace-atom",
    "number",
    "drop-pair",
)
"""Mutations that keep the parentheses balanced, so inputs get past the reader."""

OPS = ("delete", "duplicate", "swap", "open", "close", "insert", "replace", *GENTLE_OPS)
"""Every mutation operator; `insert` and the replacements use the payload text."""

ATOMS: tuple[str, ...] = ("?x", "?r", "^id", "^distance", ":elements", "$MISMATCH")
ATOMS += ("t", "cond", "R1", "O1", "robot", "object", "not", "/", "sqrt", "asin")
ATOMS += ("log", "0", "-1")


def tokens(text: str) -> list[str]:
    """`text` cut into parentheses, atoms, strings, comments and blanks."""
    return TOKEN.findall(text) or [text]


def _solid(parts: Sequence[str]) -> list[int]:
    return [i for i, t in enumerate(parts) if not t.isspace()] or [0]


def _atoms(parts: Sequence[str]) -> list[int]:
    return [i for i in _solid(parts) if parts[i] not in "()"] or [0]


def _number_positions(parts: Sequence[str]) -> list[int]:
    return [i for i, t in enumerate(parts) if t[:1].isdigit() or t[:2] in {"-0", "-1"}]


def _apply(parts: list[str], mutation: Mutation) -> list[str]:
    op = mutation.op
    solid = _atoms(parts) if op.endswith(("-atom", "-atoms")) else _solid(parts)
    at = solid[mutation.at % len(solid)]
    other = solid[mutation.other % len(solid)]
    op = op.removesuffix("-atom").removesuffix("-atoms")
    if op == "delete":
        return parts[:at] + parts[at + 1 :]
    if op == "duplicate":
        return parts[: at + 1] + [" ", parts[at]] + parts[at + 1 :]
    if op == "swap":
        swapped = list(parts)
        swapped[at], swapped[other] = swapped[other], swapped[at]
        return swapped
    if op in ("open", "close"):
        return parts[:at] + ["(" if op == "open" else ")"] + parts[at:]
    if op == "insert":
        return parts[:at] + [" ", mutation.payload, " "] + parts[at:]
    if op == "replace":
        return parts[:at] + [mutation.payload] + parts[at + 1 :]
    if op == "number":
        numbers = _number_positions(parts) or [at]
        place = numbers[mutation.at % len(numbers)]
        return parts[:place] + [mutation.payload or "0"] + parts[place + 1 :]
    if op == "drop-pair":
        return _drop_pair(parts, mutation.at)
    raise ValueError(f"unknown mutation {op!r}")


def _drop_pair(parts: list[str], at: int) -> list[str]:
    """Without one ``^attr value`` pair (not ``^id``): a missing attribute."""
    pairs = [i for i, t in enumerate(parts) if t.startswith("^") and t != "^id"]
    if not pairs:
        return parts
    start = pairs[at % len(pairs)]
    solid = [i for i in _solid(parts) if i > start]
    if not solid or parts[solid[0]] in "()":
        return parts[:start] + parts[start + 1 :]
    return parts[:start] + parts[solid[0] + 1 :]


def mutate(text: str, mutations: Sequence[Mutation]) -> str:
    """`text` with each mutation applied in turn."""
    parts = tokens(text)
    for mutation in mutations:
        parts = _apply(parts, mutation)
    return "".join(parts)


def random_payload(rng: random.Random, op: str) -> str:
    """A payload for `op`, drawn as the hypothesis strategies would."""
    if op == "number":
        return rng.choice(HUGE + NONFINITE)
    if op == "replace-atom":
        return rng.choice(ATOMS + HUGE + NONFINITE)
    choice = rng.randrange(6)
    if choice == 0:
        return rng.choice(NONFINITE + HUGE)
    if choice == 1:
        return "".join(
            chr(rng.randrange(0x20, 0x3000)) for _ in range(rng.randrange(1, 6))
        )
    if choice == 2:
        return rng.choice("abx?^:$") + "a" * rng.choice((70, 300, 5000))
    if choice == 3:
        return rng.choice(WEIRD)
    if choice == 4:
        return rng.choice(("(", ")", "()", "(()", "))", "((("))
    return rng.choice(("?x", "^id", ":elements", "$MISMATCH", "t", "cond", "/", "0"))


def random_mutations(
    rng: random.Random, count: int, ops: Sequence[str] = OPS
) -> list[Mutation]:
    """`count` random mutations from `ops` (positions wrap around the tokens)."""
    out = []
    for _ in range(count):
        op = rng.choice(ops)
        out.append(
            Mutation(
                op,
                rng.randrange(1 << 16),
                rng.randrange(1 << 16),
                random_payload(rng, op),
            )
        )
    return out


# Targets ------------------------------------------------------------------


def read_target(text: str) -> None:
    """The reader alone."""
    read(Source("<fuzz>", text))


def _document(text: str, name: str = "<fuzz>") -> LoadedFile:
    sfile = read(Source(name, text))
    digest = hashlib.sha256(text.encode("utf-8", "surrogatepass")).hexdigest()
    return LoadedFile(Path(name), digest, build_document(sfile))


@functools.cache
def _rover_file() -> LoadedFile:
    """The knowledge file, read and built once (a frozen value)."""
    return _document(rover_text(), str(ROVER))


def _files(text: str, with_knowledge: bool) -> tuple[LoadedFile, ...]:
    main = _document(text)
    return (_rover_file(), main) if with_knowledge else (main,)


def check_target(text: str, with_knowledge: bool = False) -> None:
    """Reader, builder and checker."""
    documents: list[Document] = [f.document for f in _files(text, with_knowledge)]
    for diagnostic in check_documents(documents):
        diagnostic.render()


def _dump(value: object) -> None:
    json.dumps(value, sort_keys=True, allow_nan=False)


def engine_target(text: str, with_knowledge: bool = False) -> None:
    """Load, infer, simulate and plan, with every result written as JSON."""
    problem = problem_of(_files(text, with_knowledge), ENGINE_SETTINGS)
    state = infer(problem.kb, initial_percepts(problem), problem.settings)
    _dump([b.to_json() for b in state.beliefs])
    _simulate_one(problem, state)
    tracer = ListTracer()
    result = plan_task(problem, tracer)
    _dump([event.to_json() for event in tracer.events])
    _dump([[p.average_utility, p.utility, p.steps] for p in result.plans])


def _simulate_one(problem: Problem, state: State) -> None:
    for text in INTENTIONS:
        try:
            intention = parse_intention(text, problem.kb)
        except PugError:
            continue
        skill = problem.kb.skill(intention.skill)
        assert skill is not None
        tracer = ListTracer()
        run = simulate(
            problem,
            state.percepts,
            [intention],
            target_of(skill, intention.args),
            tracer=tracer,
        )
        _dump([event.to_json() for event in tracer.events])
        _dump([run.utility, run.average_utility])
        return


CLI_COMMANDS: tuple[tuple[str, ...], ...] = (
    ("check", "{file}", "--json"),
    ("infer", "{file}", "--json"),
    ("plan", "{file}", "--json", *(f"--set={n}={v}" for n, v in ENGINE_SETTINGS)),
    (
        "simulate",
        "{file}",
        "--json",
        "--intention",
        "(move-to R1 O1)",
        "--set=step-limit=40",
    ),
)


class InternalError(AssertionError):
    """The command line reported a bug in pugu (an exception not a PugError)."""


def cli_target(text: str, folder: Path, command: int = 0) -> int:
    """Run one ``pugu`` command on `text` written to a file; return its exit code.

    Raises:
        InternalError: on ``internal error``, a traceback, an unknown exit
            code, or ``--json`` output that does not parse.
    """
    from pugu.cli import main

    path = folder / "fuzz.pug"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    args = [a.replace("{file}", str(path)) for a in CLI_COMMANDS[command]]
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(args)
    message = err.getvalue()
    if "internal error" in message or "Traceback" in message:
        raise InternalError(message)
    if code not in (0, 1, 2, 3):
        raise InternalError(f"exit code {code}: {message}")
    if out.getvalue().strip():
        try:
            json.loads(out.getvalue())
        except ValueError as exc:
            raise InternalError(f"--json output does not parse: {exc}") from None
    return code


Target = Callable[[str], object]
