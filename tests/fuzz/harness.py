"""The fuzzing harness: seeds, mutations and targets shared by tests and campaigns.

Seeds are the shipped rover files: each scenario with its knowledge file
inlined (one self-contained problem text), the knowledge file alone, and
each top-level form and rule on its own (small inputs); and the vacuum,
drone and mooring domains' files the same way (knowledge alone, scenarios
inlined), for what the rover's do not use. A `Mutation` edits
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
- `paths_target`: a problem planned and simulated twice, in the generated
  simulation loop (`pugu.fast.simulation.Runner`) and with the reference forced;
  any difference in plans, traces, trajectories or errors raises
  `Divergence`;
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
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from unittest import mock

from pugu.domains import DOMAINS_DIR
from pugu.errors import PugError
from pugu.fast.decline import Decline
from pugu.fast.simulation import Runner
from pugu.inference import infer
from pugu.kb.check import check_documents
from pugu.kb.load import LoadedFile, Problem, problem_of
from pugu.lang.build import Document, build_document
from pugu.lang.reader import read
from pugu.lang.sexpr import SList
from pugu.lang.span import Source, Span
from pugu.mind.intentions import Intention, target_of
from pugu.mind.state import Percepts, State
from pugu.notation import parse_intention
from pugu.processing import initial_percepts
from pugu.simulation import Step, simulate, trajectory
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


OTHER_DOMAINS = ("vacuum", "drone", "mooring")
"""Shipped domains whose files use what the rover's do not: declared noise
and tolerances, constraints (``:violation``), positions, PID gains."""


def seeds() -> list[Seed]:
    """Every seed, small ones (single forms) last.

    The rover's files, then each other domain's knowledge file and its
    scenarios made self-contained (`OTHER_DOMAINS`), then the rover's forms.
    """
    out = [Seed("rover", rover_text(), False)]
    for path in SCENARIOS:
        scenario = path.read_text(encoding="utf-8")
        out.append(Seed(f"{path.stem}+rover", inline(scenario), False))
        out.append(Seed(path.stem, KNOWLEDGE_LINE.sub("", scenario), True))
    for domain in OTHER_DOMAINS:
        knowledge = (DOMAINS_DIR / domain / f"{domain}.pug").read_text(encoding="utf-8")
        out.append(Seed(domain, knowledge, False))
        for path in sorted((DOMAINS_DIR / domain / "scenarios").glob("*.pug")):
            scenario = KNOWLEDGE_LINE.sub("", path.read_text(encoding="utf-8"))
            out.append(Seed(f"{path.stem}+{domain}", f"{knowledge}\n{scenario}", False))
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


PATH_RUNS: tuple[tuple[str, ...], ...] = (
    ("(move-to R1 O1)",),
    ("(turn-to-oblique R1 O1)",),
    ("(move-to R1 O3)", "(avoid-on-left R1 O1)"),
)
"""The intentions `paths_target` simulates (the first is primary)."""


class Divergence(AssertionError):
    """The generated simulation loop and the general path gave different results."""

    def __init__(self, label: str, fast: str, slow: str) -> None:
        at = next(
            (i for i, (a, b) in enumerate(zip(fast, slow, strict=False)) if a != b),
            min(len(fast), len(slow)),
        )
        start = max(0, at - 300)
        super().__init__(
            f"the paths differ in {label} at character {at}"
            f" (lengths {len(fast)} and {len(slow)}):\n"
            f"loop:    ...{fast[start : at + 300]}\n"
            f"general: ...{slow[start : at + 300]}"
        )
        self.label = label
        self.fast = fast
        self.slow = slow


def _declined(*_: object) -> Runner:
    raise Decline("the reference is forced")


@contextlib.contextmanager
def general_path() -> Iterator[None]:
    """Every simulation by the reference cycle: the fast tier's loop declines.

    Restored on the way out, whatever is raised (the runner's timeout too);
    tests/fast/test_cycle.py runs its comparisons with it as well.
    """
    with mock.patch.object(Runner, "of", staticmethod(_declined)):
        yield


def _error(error: PugError) -> str:
    return f"{type(error).__name__}: {error.render()}"


@dataclass(frozen=True, slots=True)
class _Runs:
    """One path's results, each as a labelled ``repr``, and what happened."""

    views: tuple[tuple[str, str], ...]
    errors: tuple[str, ...]  # the names of the `PugError`s raised
    cpu_limit: bool  # planning stopped by the CPU-time limit


def planned(problem: Problem) -> tuple[list[tuple[str, str]], list[str], bool]:
    """The plan result and its trace as labelled ``repr`` views.

    Also the names of the `PugError`s raised, and whether planning stopped
    at the CPU-time limit.
    """
    tracer = ListTracer()
    try:
        result = plan_task(problem, tracer)
    except PugError as error:
        shown, errors, cpu = _error(error), [type(error).__name__], False
    else:
        plans = [
            (
                p.utility,
                p.steps,
                p.complete,
                [
                    (m.intentions, m.steps, m.utility, m.final, m.negative)
                    for m in p.motion_plans
                ],
            )
            for p in result.plans
        ]
        stats = replace(result.stats, seconds=0.0)
        shown = repr((result.status, result.limit, plans, stats))
        errors, cpu = [], result.limit == "cpu-limit"
    trace = repr(tracer.events)
    return [("the plan", shown), ("the planning trace", trace)], errors, cpu


def _simulated(
    problem: Problem, start: Percepts, intentions: list[Intention], label: str
) -> tuple[list[tuple[str, str]], list[str]]:
    """Every step of a trajectory, then the summary `simulate` keeps (untraced)."""
    skill = problem.kb.skill(intentions[0].skill)
    assert skill is not None
    target = target_of(skill, intentions[0].args)
    views: list[tuple[str, str]] = []
    errors: list[str] = []
    steps: list[Step] = []
    try:
        steps.extend(trajectory(problem, start, intentions, target))
        shown = repr(steps)
    except PugError as error:
        shown = repr(steps) + " then " + _error(error)
        errors.append(type(error).__name__)
    views.append((f"the trajectory of {label}", shown))
    try:
        shown = repr(simulate(problem, start, intentions, target))
    except PugError as error:
        shown = _error(error)
        errors.append(type(error).__name__)
    views.append((f"the simulation of {label}", shown))
    return views, errors


def _path_runs(
    problem: Problem, start: Percepts, runs: list[tuple[str, list[Intention]]]
) -> _Runs:
    views, errors, cpu = planned(problem)
    for label, intentions in runs:
        more, failed = _simulated(problem, start, intentions, label)
        views += more
        errors += failed
    return _Runs(tuple(views), tuple(errors), cpu)


def _intentions(problem: Problem) -> list[tuple[str, list[Intention]]]:
    """The `PATH_RUNS` whose intentions and target the problem's skills allow."""
    runs = []
    for texts in PATH_RUNS:
        try:
            intentions = [parse_intention(t, problem.kb) for t in texts]
            skill = problem.kb.skill(intentions[0].skill)
            assert skill is not None
            target_of(skill, intentions[0].args)
        except PugError:
            continue
        runs.append((" ".join(texts), intentions))
    return runs


def paths_target(text: str, with_knowledge: bool = False) -> str:
    """Plan and simulate on both paths; the outcome, or `Divergence`.

    Loading and inferring the initial state may raise a `PugError` (not a
    finding). Then planning (with a `ListTracer`) and the `PATH_RUNS`
    trajectories run in the generated loop and again on the general path,
    each giving its result or the `PugError` it raised; the first result
    that differs (by ``repr``, which tells -0.0 from 0.0) is raised as a
    `Divergence`. A plan stopped by the CPU-time limit on either path
    depends on timing: its plan and trace are not compared.

    Returns:
        ``ok``; ``ok: <error> alike`` when both paths raised the same
        `PugError` somewhere; ``ok: cpu-limit`` when the plan was not
        compared.
    """
    problem = problem_of(_files(text, with_knowledge), ENGINE_SETTINGS)
    start = infer(problem.kb, initial_percepts(problem), problem.settings).percepts
    runs = _intentions(problem)
    fast = _path_runs(problem, start, runs)
    with general_path():
        slow = _path_runs(problem, start, runs)
    cpu = fast.cpu_limit or slow.cpu_limit
    for (label, one), (other_label, other) in zip(fast.views, slow.views, strict=True):
        assert label == other_label
        if cpu and label.startswith("the plan"):
            continue
        if one != other:
            raise Divergence(label, one, other)
    if cpu:
        return "ok: cpu-limit"
    if fast.errors:
        return f"ok: {fast.errors[0]} alike"
    return "ok"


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
