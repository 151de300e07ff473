"""The mental-simulation loop of one knowledge base, generated as one function.

A simulated cycle (paper 4.2, 4.3) scores the state with the motives, tests
the primary target, sums the intentions' controls, writes them capped,
adds the processes' changes and infers the next state's beliefs. Run as
calls into the engines, the bookkeeping between the rules costs more than
the rules. `simulation_loop` writes the whole cycle as one generator
function, with the fused motives, processes and (when every stratum is
simple) concepts inlined in it, and the intentions' generated skills
called from it. It yields ``(step, next state)`` for every cycle, the next
state None at the end; see `pugu.fast.kinds.LoopArgs` for its argument
and `pugu.cycle.reference_cycle` for the reference it must agree with,
value for value; its text is in `pugu.fast.looptext`.

Consecutive changes of one entity share its table lookups; a change is
always a float (the processes' code checks each value it adds). A cycle
never adds or removes entities (a change to an unknown one is declined),
so the ids of each type's rows are listed once per run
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

from pugu.errors import PugResourceError
from pugu.expr.codegen import constant, define
from pugu.fast import fusion
from pugu.fast import looptext as text
from pugu.fast.kinds import RuleText, SimulationLoop, Texts
from pugu.fast.loopruntime import NAMES
from pugu.fast.looptext import WIDE_SUBSETS
from pugu.fast.ruletext import Part, layout, section
from pugu.fast.wide import Wide, changes_local, columns_local
from pugu.kb.model import Motive, Process
from pugu.kb.strata import Stratum
from pugu.lang.syntax import MotiveKind


def simulation_loop(
    strata: Sequence[Stratum],
    motives: Sequence[Motive],
    processes: Sequence[Process],
    texts: Texts,
    wide: Wide | None = None,
) -> SimulationLoop | None:
    """The loop of these rules; None where a rule has no generated text (or none).

    When every stratum is simple its concepts are inlined (`_inference`);
    otherwise the loop infers by calling ``infer``. With `wide`, the rules
    over its types run on their columns (`pugu.fast.columns`); a rule over
    one without a column text, or knowledge that is not all simple, has no
    such loop.
    """
    rules = [m.rule for m in motives] + [p.rule for p in processes]
    rules += [c.rule for s in strata for c in s.concepts]
    if not rules:
        return None  # nothing changes: the reference path is as fast
    if wide is not None:
        if not all(s.simple for s in strata):
            return None
        texts = wide.chosen(texts, strata, motives, processes)
    motive_parts = fusion.motive_parts([texts.motives[m.rule.order] for m in motives])
    process_parts = fusion.process_parts(
        [texts.processes[p.rule.order] for p in processes]
    )
    if motive_parts is None or process_parts is None:
        return None
    namespace: dict[str, object] = dict(NAMES)
    if wide is not None:
        namespace.update(wide.names)
        namespace["_g_WIDE"] = wide.kinds
    lines = [_start(len(motives), wide), text.SCORE]
    lines += _section(motive_parts, namespace)
    lines += _scoring(motives)
    lines += [text.ENDS, text.WRITE.replace("{rows}", text.ROWS)]
    lines += _changes(wide)
    lines += _section(process_parts, namespace)
    lines += [text.STEP, _apply(wide)]
    simple = all(s.simple for s in strata)
    inference = (
        _inference(strata, texts.concepts, namespace, wide)
        if simple
        else [text.INFER_GENERAL]
    )
    if inference is None:
        return None
    lines += [*inference, text.END]
    source = text.with_rules(
        "".join(line if line.endswith("\n") else f"{line}\n" for line in lines)
    )
    label = "simulation loop" if wide is None else "simulation loop over columns"
    try:
        defined = define(source, namespace, label, rules[0].span)
    except PugResourceError:
        return None
    loop: SimulationLoop = defined["_loop"]
    return loop


def _start(motives: int, wide: Wide | None) -> str:
    """The start of a run: locals, the wide types' columns, the cycle's indexes."""
    columns = ""
    if wide is not None:
        columns = text.WIDE_START + "".join(
            f"    {columns_local(k)} = _columns_of(_g_state.percepts, {constant(k)})\n"
            for k in sorted(wide.kinds)
        )
    return text.START.format(
        locals=text.locals_text(),
        emitters=_emitters(motives),
        columns=columns,
        indexes=text.INDEXES if wide is None else text.WIDE_INDEXES,
    )


def _changes(wide: Wide | None) -> list[str]:
    """Each wide type's totals of changes, empty at the start of a cycle's changes."""
    if wide is None:
        return []
    return [
        f"        {changes_local(k)} = _Changes(_len({columns_local(k)}.ids))"
        for k in sorted(wide.kinds)
    ]


def _apply(wide: Wide | None) -> str:
    """The changes applied: the scalar rows, then (if any) the wide types' columns."""
    apply = text.APPLY.replace("{rows}", text.ROWS)
    if wide is None:
        return (
            apply.replace("{still}", text.STILL_END)
            .replace("{applied}", "")
            .replace("{percepts}", text.PERCEPTS)
        )
    kinds = sorted(wide.kinds)
    moving = " or ".join(f"{changes_local(k)}.moving()" for k in kinds)
    applied = "".join(
        text.WIDE_APPLIED.replace("{hex}", k.encode().hex()) for k in kinds
    )
    columns = "".join(f"{columns_local(k)}, " for k in kinds)
    return (
        apply.replace("{still}", text.WIDE_STILL.replace("{moving}", moving))
        .replace("{applied}", applied)
        .replace("{percepts}", text.WIDE_PERCEPTS.replace("{columns}", columns))
    )


def _inference(
    strata: Sequence[Stratum],
    texts: Sequence[RuleText | None],
    namespace: dict[str, object],
    wide: Wide | None = None,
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
    columnar = {} if wide is None else wide.predicates
    for index, (stratum, parts) in enumerate(zip(strata, grouped, strict=True)):
        lines += _stratum(index, stratum, parts, table, namespace, columnar)
    lines += ["        if _n > _maxb:", "            raise _Replay"]
    ordered = frozenset().union(*(s.ordered for s in strata))
    lines.append("        _g_bt = {}")
    for name in names:
        lines += _indexed(name, table[name], name in ordered or name in columnar)
    beliefs = "_new_beliefs" if wide is None else "_column_beliefs"
    if wide is not None:
        lines.append(WIDE_SUBSETS)
    return [
        *lines,
        f"        _g_beliefs = {beliefs}(_g_bt)",
        "        _g_following = _tnew(_State, (_g_percepts, _g_beliefs, ()))",
        "        _g_first = False",
    ]


def _stratum(
    index: int,
    stratum: Stratum,
    parts: Sequence[Part],
    table: Mapping[str, str],
    namespace: dict[str, object],
    columnar: Mapping[str, str],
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
    predicates = sorted(stratum.names)
    return [
        f"        if {first}not _g_changed.isdisjoint(_g_S{index}):",
        *(
            f"            {local} = {_empty(name, columnar)}"
            for name, local in zip(predicates, tables, strict=True)
        ),
        *body,
        "        else:",
        "            _maxb -= " + " + ".join(f"_len({t})" for t in tables),
    ]


def _empty(name: str, columnar: Mapping[str, str]) -> str:
    """A predicate's empty table: a dictionary, or beliefs from a type's columns."""
    kind = columnar.get(name)
    if kind is None:
        return "{}"
    return f"_BeliefColumns({constant(name)}, {columns_local(kind)})"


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
