"""The mental-simulation loop of one knowledge base, generated as one function.

A simulated cycle (paper 4.2, 4.3) scores the state with the motives, tests
the primary target, sums the intentions' controls, writes them capped,
adds the processes' changes and infers the next state's beliefs. Run as
calls into the engines, the bookkeeping between the rules costs more than
the rules. `simulation_loop` writes the whole cycle as one generator
function, with the fused motives, processes and (when every stratum is
simple) concepts inlined in it, and the intentions' generated skills
called from it. It yields ``(step, next state)`` for every cycle, the next
state None at the end; see `pugu.cycle` for its arguments and for the
general path it must agree with, value for value.

Consecutive changes of one entity share its table lookups; a change is
always a float (the processes' code checks each value it adds). A cycle
never adds or removes entities (a change to an unknown one asks for the
general path), so the ids of each type's rows are listed once per run
(what the loop calls at run time is in `pugu.fast.loopruntime`).

The loop raises `Decline` (or a fault of the user's arithmetic, which
`pugu.fast.simulation` turns into one) wherever the reference path must
decide: an undeclared control, a change to an unknown entity or to a value
that is not a float, a sum that is not finite, too many beliefs, any fault
in a rule. It changes nothing it is given until it yields a cycle, so the
door (`pugu.cycle.cycles`) can replay that cycle on the reference path and
go on. It needs only the rules' texts (`pugu.fast.compiled` makes it when
first asked for).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from pugu.errors import PugResourceError
from pugu.expr.codegen import constant, define
from pugu.fast import fusion
from pugu.fast.kinds import RuleText, SimulationLoop
from pugu.fast.loopruntime import NAMES
from pugu.fast.ruletext import Part, layout, section
from pugu.kb.model import Motive, Process
from pugu.kb.strata import Stratum
from pugu.lang.syntax import MotiveKind
from pugu.mind import semantics

LOCALS = (
    ("_g_state", "state"),
    ("_g_index", "index"),
    ("_g_limit", "limit"),
    ("_g_tkey", "target"),
    ("_g_neg", "negated"),
    ("_g_goals", "goals"),
    ("_g_done", "done"),
    ("_g_record", "record"),
    ("_g_skills", "skills"),
    ("_g_caps", "caps"),
    ("_th", "threshold"),
    ("_vt", "inference_threshold"),
    ("_g_maxb", "max_beliefs"),
    ("_g_infer", "infer"),
)
"""The loop's locals set from its one argument (`pugu.fast.kinds.LoopArgs`).

They hold the start state and its step index; the step limit; the primary
target's key and whether it is negated; the goals and the goals achieved
(updated as cycles are yielded); whether steps record their controls and
changes; ``(intention, skill rule bound to its args)`` for each intention;
the control caps by entity type; the satisfaction and inference
thresholds; the belief limit; and the inference entry point (``infer(
percepts, state, changes) -> state``, for knowledge that is not all simple).
The records it makes (``Step``, ``State``, ...) are in its namespace
(`pugu.fast.loopruntime.NAMES`).
"""


_START = """\
def _loop(_g_args):
{locals}    _g_first = True
    _g_dkeys = None
    _g_idents = _dict()
    _g_tpred, _g_tids = _g_tkey
    _g_controlled = _controlled(_g_caps, _g_state.percepts.rows)
    if not _plain(_g_state.percepts.tables):
        raise _Replay
{emitters}    while True:
        _g_P = _g_state.percepts
        _g_B = _g_state.beliefs
        _g_R = _g_P.rows
        _g_I = _g_P.tables
        _Rget = _g_R.get
        _Iget = _g_I.get
        _Tget = _g_B.tables.get
"""

_SCORE = """\
        _g_ach = []
        _g_ev = []
"""

_ENDS = """\
        _g_utilities = _tuple(_g_ev)
        _g_q = _dget(_Tget(_g_tpred, _NOB), _g_tids)
        _g_ver = 0.0 if _g_q is None else _bver(_g_q)
        if @REACHED@ or _g_index + 1 >= _g_limit:
            _g_done.update(_g_ach)
            yield _tnew(_Step, (_g_index, _g_state, _g_utilities, (), (), ())), None
            return
        _g_sums = {}
        _g_sget = _g_sums.get
        _g_active = []
        for _g_intention, _g_code in _g_skills:
            _g_found = _g_code(_Rget, _Iget, _Tget, _th)
            if _g_found is not None:
                _g_mm, _g_values = _g_found
                for _g_ea, _g_x in _g_values:
                    _g_sums[_g_ea] = @SUM@
                _g_active.append(_tnew(_AI, (_g_intention, _g_mm, _g_values)))
        _g_active = _tuple(_g_active)
        for _g_x in _g_sums.values():
            if _g_x - _g_x != 0.0:
                raise _Replay  # the reference path names the intentions
"""

_WRITE = """\
        _g_rows = _dict(_g_R)
        _g_fresh = {}
        _g_kinds = _set()
        _g_pairs = []
        _g_pair_add = _g_pairs.append
        _g_written = {}
        _g_copied = _set()
        for _g_kind, _g_entity, _g_specs in _g_controlled:
            _g_table = _Iget(_g_entity)
            _g_copy = None
            for _g_attr, _g_low, _g_high, _g_key, _g_pair in _g_specs:
                _g_x = _g_sget(_g_key, 0.0)
                _g_x = @CAP_LOW@
                _g_x = _g_written[_g_key] = @CAP_HIGH@
                _g_old = _g_table.get(_g_attr, _MISSING)
                if @SAME_WRITTEN@:
                    continue
                if _g_copy is None:
                    _g_copy = _g_fresh[_g_entity] = _dict(_g_table)
                    _g_copied.add(_g_kind)
                _g_copy[_g_attr] = _g_x
                _g_pair_add(_g_pair)
                if _g_old is _MISSING:
                    _g_kinds.add(_g_kind)
        if not _g_sums.keys() <= _g_written.keys():
            raise _Replay
        _g_tables = _dict(_g_I)
        _g_tables.update(_g_fresh)
        _Iget = _g_tables.get
{rows}        _Rget = _g_rows.get
        _D = {}
        _Dget = _D.get
"""

_ROWS = """\
        for _g_kind in _g_copied:
            _g_ids = _g_idents.get(_g_kind)
            if _g_ids is None:
                _g_ids = _g_idents[_g_kind] = _entities(_g_kind, _g_rows[_g_kind])
            _g_rows[_g_kind] = _tuple(_zip(_g_ids[0], _map(_Iget, _g_ids[1])))
"""
"""New rows for the types whose tables were copied (``_g_copied``)."""

_APPLY = """\
        for _g_x in _D.values():
            if not @STILL@:
                break
        else:
            _g_done.update(_g_ach)
            yield _g_made_step, None
            return
        _g_copied = _set()
        _g_xs = _iter(_D.values())
        for _g_kind, _g_entity, _g_changes in _g_plan:
            _g_found = _Iget(_g_entity)
            if _g_found is None:
                raise _Replay
            _g_table = _g_fresh.get(_g_entity)
            for (_g_attr, _g_pair), _g_x in _zip(_g_changes, _g_xs):
                _g_old = _g_found[_g_attr]
                _g_total = @TOTAL@  # a symbol raises
                if _g_total - _g_total != 0.0:
                    raise _Replay
                if @SAME_TOTAL@:
                    continue
                if _g_table is None:
                    _g_found = _g_table = _g_fresh[_g_entity] = _dict(_g_found)
                    _g_tables[_g_entity] = _g_table
                    _g_copied.add(_g_kind)
                _g_table[_g_attr] = _g_total
                _g_pair_add(_g_pair)
{rows}        _g_attrs = _set(_g_pairs)
        _g_percepts = _Percepts(_g_rows, _g_tables)
"""

_INFER_GENERAL = """\
        _g_following = _g_infer(_g_percepts, _g_state, (_g_kinds, _g_attrs))
"""

_END = """\
        _g_done.update(_g_ach)
        yield _g_made_step, _g_following
        _g_state = _g_following
        _g_index += 1
"""


_STEP = """\
        _g_keys = _tuple(_D)
        if _g_keys != _g_dkeys:
            _g_dkeys = _g_keys
            _g_dorder = _sorted(_range(_len(_g_keys)), key=_g_keys.__getitem__)
            if _g_dorder == _list(_range(_len(_g_keys))):
                _g_dorder = None  # in sorted order already
            _g_plan = _plan(_g_keys)
        if _g_record:
            _g_items = _tuple(_zip(_g_dkeys, _D.values()))  # the keys kept
            _g_made_step = _tnew(_Step, (
                _g_index, _g_state, _g_utilities, _g_active,
                _tuple(_g_written.items()),
                _g_items if _g_dorder is None else _tuple(
                    _map(_g_items.__getitem__, _g_dorder)
                ),
            ))
        else:
            _g_made_step = _tnew(
                _Step, (_g_index, _g_state, _g_utilities, _g_active, (), ())
            )
"""
"""The cycle's step; its controls and changes, sorted, only when recorded.

The controls are written in sorted order (`pugu.processing.Processing.caps`
is sorted, rows are sorted by id); the changes come in the processes'
order (each entity's in attribute order: `pugu.fast.rulebody.process_code`),
whose sorting permutation is found once for each new sequence of keys, and
often is none; while the keys repeat, the records share the first ones.
The changes are applied entity by entity, as planned once for the keys
(`_plan`).
"""


def simulation_loop(
    strata: Sequence[Stratum],
    motives: Sequence[Motive],
    processes: Sequence[Process],
    texts: Texts,
) -> SimulationLoop | None:
    """The loop of these rules; None where a rule has no generated text (or none).

    When every stratum is simple its concepts are inlined (`_inference`);
    otherwise the loop infers by calling ``infer``.
    """
    rules = [m.rule for m in motives] + [p.rule for p in processes]
    rules += [c.rule for s in strata for c in s.concepts]
    if not rules:
        return None  # nothing changes: the reference path is as fast
    motive_parts = fusion.motive_parts([texts.motives[m.rule.order] for m in motives])
    process_parts = fusion.process_parts(
        [texts.processes[p.rule.order] for p in processes]
    )
    if motive_parts is None or process_parts is None:
        return None
    namespace: dict[str, object] = dict(NAMES)
    start = _START.format(locals=_locals(), emitters=_emitters(len(motives)))
    lines = [start, _SCORE]
    lines += _section(motive_parts, namespace)
    lines += _scoring(motives)
    lines += [_ENDS, _WRITE.replace("{rows}", _ROWS)]
    lines += _section(process_parts, namespace)
    lines += [_STEP, _APPLY.replace("{rows}", _ROWS)]
    simple = all(s.simple for s in strata)
    inference = (
        _inference(strata, texts.concepts, namespace) if simple else [_INFER_GENERAL]
    )
    if inference is None:
        return None
    lines += [*inference, _END]
    source = _rules(
        "".join(line if line.endswith("\n") else f"{line}\n" for line in lines)
    )
    try:
        defined = define(source, namespace, "simulation loop", rules[0].span)
    except PugResourceError:
        return None
    loop: SimulationLoop = defined["_loop"]
    return loop


@dataclass(frozen=True, slots=True)
class Texts:
    """The rules' generated texts, by their order in the knowledge file."""

    concepts: Sequence[RuleText | None]
    motives: Sequence[RuleText | None]
    processes: Sequence[RuleText | None]


def _rules(source: str) -> str:
    """`source` with each ``@RULE@`` mark written as `pugu.mind.semantics` says."""
    for mark, text in _RULES.items():
        source = source.replace(f"@{mark}@", text)
    return source


_RULES = {
    "REACHED": semantics.SATISFIED.format(
        veracity=f"(({semantics.NEGATED.format(veracity='_g_ver')}) "
        "if _g_neg else _g_ver)",
        threshold="_th",
    ),
    "SUM": semantics.ADDED.format(old="_g_sget(_g_ea, 0.0)", value="_g_x"),
    "CAP_LOW": semantics.CAPPED_LOW.format(value="_g_x", low="_g_low"),
    "CAP_HIGH": semantics.CAPPED_HIGH.format(value="_g_x", high="_g_high"),
    "SAME_WRITTEN": semantics.SAME_FLOAT.format(old="_g_old", new="_g_x"),
    "STILL": semantics.STILL_TEXT.format(change="_g_x"),
    "TOTAL": semantics.ADDED.format(old="_g_old", value="_g_x"),
    "SAME_TOTAL": semantics.SAME_FLOAT.format(old="_g_old", new="_g_total"),
}
"""The architecture's rules the loop's templates mark (``@NAME@``)."""


def _locals() -> str:
    """The prologue lines that set the loop's locals from its argument."""
    return "".join(f"    {local} = _g_args.{field}\n" for local, field in LOCALS)


def _inference(
    strata: Sequence[Stratum],
    texts: Sequence[RuleText | None],
    namespace: dict[str, object],
) -> list[str] | None:
    """The next state's beliefs by the simple strata's concepts, inlined.

    A stratum whose inputs (types with new attribute names, ``(type,
    attribute)`` pairs changed) did not change keeps the tables of the
    state before, which the loop holds in its locals ``_g_b0, _g_b1, ...``
    (one per predicate, ids to row). The tables are then the beliefs, in
    sorted order, as `pugu.mind.state.Beliefs.of_tables` makes them.
    """
    names = sorted({name for s in strata for name in s.names})
    table = {name: f"_g_b{i}" for i, name in enumerate(names)}
    grouped: list[list[Part]] = []
    for stratum in strata:
        parts: list[Part] = []
        for concept in stratum.concepts:
            text = texts[concept.rule.order]
            if text is None:
                return None
            parts.append(((f"_F = {table[concept.name]}",), text))
        grouped.append(parts)
    prologue, _, _ = layout([p for parts in grouped for p in parts], " " * 8)
    namespace["_g_ALL"] = frozenset().union(*(_inputs(s) for s in strata))
    lines = [
        "        if _g_first:",
        "            _g_changed = _g_ALL",
        "        else:",
        "            _g_changed = _g_attrs | _g_kinds if _g_kinds else _g_attrs",
        *prologue,  # sets _n, the new beliefs of this cycle, to 0
        "        _maxb = _g_maxb",  # less the beliefs kept, as strata are kept
    ]
    for index, (stratum, parts) in enumerate(zip(strata, grouped, strict=True)):
        lines += _stratum(index, stratum, parts, table, namespace)
    lines += ["        if _n > _maxb:", "            raise _Replay"]
    ordered = frozenset().union(*(s.ordered for s in strata))
    lines.append("        _g_bt = {}")
    for name in names:
        lines += _indexed(name, table[name], name in ordered)
    return [
        *lines,
        "        _g_beliefs = _new_beliefs(_g_bt)",
        "        _g_following = _tnew(_State, (_g_percepts, _g_beliefs))",
        "        _g_first = False",
    ]


def _stratum(
    index: int,
    stratum: Stratum,
    parts: Sequence[Part],
    table: Mapping[str, str],
    namespace: dict[str, object],
) -> list[str]:
    """Run one stratum's concepts into fresh tables, or keep the tables it had.

    A stratum that reads nothing runs only on a run's first cycle (``_g_ALL``
    stands for everything changed there).
    """
    inputs = _inputs(stratum)
    namespace[f"_g_S{index}"] = inputs
    tables = [table[name] for name in sorted(stratum.names)]
    _, body, names = layout(parts, " " * 12)
    namespace.update(names)
    first = "" if inputs else "_g_first or "
    return [
        f"        if {first}not _g_changed.isdisjoint(_g_S{index}):",
        *(f"            {local} = {{}}" for local in tables),
        *body,
        "        else:",
        "            _maxb -= " + " + ".join(f"_len({t})" for t in tables),
    ]


def _inputs(stratum: Stratum) -> frozenset[object]:
    """What a stratum reads: types (with new attribute names) and (type, attribute)."""
    return frozenset((*stratum.kinds, *stratum.attributes))


def _indexed(name: str, local: str, ordered: bool) -> list[str]:
    """Add one predicate's table (if not empty) to the beliefs, sorted by ids."""
    key = constant(name)
    if ordered:
        return [f"        if {local}:", f"            _g_bt[{key}] = {local}"]
    return [
        f"        if _len({local}) == 1:",
        f"            _g_bt[{key}] = {local}",
        f"        elif {local}:",
        f"            _g_keys = _sorted({local})",
        f"            {local} = _g_bt[{key}] = _dict(",
        f"                _zip(_g_keys, _map({local}.__getitem__, _g_keys))",
        "            )",
    ]


def _section(parts: Sequence[Part], namespace: dict[str, object]) -> list[str]:
    """`parts` at the loop body's indentation, their names added to `namespace`."""
    lines, names = section(parts, " " * 8)
    namespace.update(names)
    return lines


def _emitters(count: int) -> str:
    """One list per motive for its values, and ``_Es``, their appenders.

    They are made once per run; scoring empties the lists it reads.
    """
    lines = [f"    _g_m{i} = []\n" for i in range(count)]
    appenders = "".join(f"_g_m{i}.append, " for i in range(count))
    return "".join(lines) + f"    _Es = ({appenders})\n"


def _scoring(motives: Sequence[Motive]) -> list[str]:
    """Each motive's values as utility events; achievements once, for goals only."""
    lines: list[str] = []
    for index, motive in enumerate(motives):
        kind = "_g_ACH" if motive.kind is MotiveKind.ACHIEVEMENT else "_g_MAINT"
        lines += [
            f"        if _g_m{index}:",
            f"            for _g_ids, _g_x in _g_m{index}:",
            f"                _g_key = ({constant(motive.head.predicate)}, _g_ids)",
        ]
        if motive.kind is MotiveKind.ACHIEVEMENT:
            lines += [
                "                if _g_key not in _g_goals or _g_key in _g_done"
                " or _g_key in _g_ach:",
                "                    continue",
                "                _g_ach.append(_g_key)",
            ]
        lines += [
            f"                _g_ev.append(_tnew(_UE, (_g_index, "
            f"{constant(motive.name)}, _g_key, _g_x, {kind})))",
            f"            _g_m{index}.clear()",
        ]
    return lines
