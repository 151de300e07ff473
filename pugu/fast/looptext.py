"""The text of the simulation loop (`pugu.fast.loop`): its templates, rules marked.

The templates are the parts of one generated cycle, in order: the start of
a run (`START`, its locals set from `LOCALS`), scoring (`SCORE`), the end
test and the skills (`ENDS`), the control writes (`WRITE`, with `ROWS`),
the step record (`STEP`), the changes (`APPLY`) and the next state
(`INFER_GENERAL` or the inlined concepts, then `END`). Where a template
applies a rule of the architecture it holds a mark, ``@NAME@``, that
`with_rules` replaces by that rule's text from `pugu.mind.semantics`, so
the rule is written in one place.
"""

from __future__ import annotations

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


START = """\
def _loop(_g_args):
{locals}    _g_first = True
    _g_dkeys = None
    _g_idents = _dict()
    _g_tpred, _g_tids = _g_tkey
    _g_controlled = _controlled(_g_caps, _g_state.percepts.rows)
    if not _plain(_g_state.percepts):
        raise _Replay
{columns}{emitters}    while True:
        _g_P = _g_state.percepts
        _g_B = _g_state.beliefs
        _Tget = _g_B.tables.get
{indexes}"""

INDEXES = """\
        _g_R = _g_P.rows
        _g_I = _g_P.tables
        _Rget = _g_R.get
        _Iget = _g_I.get
        _Sget = _Tget
"""
"""The scalar loop's indexes: the state's own (``_Sget``: the skills' beliefs)."""

WIDE_START = """\
    _raising()
    _g_SR, _g_ST = _split(_g_state.percepts, _g_WIDE)
    _g_lookups = _g_args.lookups
    _g_SB = _subsets(_g_state.beliefs.tables, _g_lookups)
"""
"""A loop over wide types keeps the other types' rows and tables itself."""

WIDE_INDEXES = """\
        _g_R = _g_SR
        _g_I = _g_ST
        _Rget = _g_P.rows.get
        _Iget = _g_P.tables.get
        _Sget = _g_SB.get
"""
"""Its indexes: the other types' for its own work, the state's (which make a
wide type's rows when first read) for the rules, and for the skills and the
target the beliefs they may look up (`pugu.fast.columns.subsets`)."""

WIDE_SUBSETS = """\
        _g_SB = _subsets(_g_bt, _g_lookups)
"""

SCORE = """\
        _g_ach = []
        _g_ev = []
"""

ENDS = """\
        _g_utilities = _tuple(_g_ev)
        _g_q = _dget(_Sget(_g_tpred, _NOB), _g_tids)
        _g_ver = @HELD@
        if @REACHED@ or _g_index + 1 >= _g_limit:
            _g_done.update(_g_ach)
            yield _tnew(_Step, (_g_index, _g_state, _g_utilities, (), (), ())), None
            return
        _g_sums = {}
        _g_sget = _g_sums.get
        _g_active = []
        for _g_intention, _g_code in _g_skills:
            _g_found = _g_code(_Rget, _Iget, _Sget, _th)
            if _g_found is not None:
                _g_mm, _g_values = _g_found
                for _g_ea, _g_x in _g_values:
                    _g_sums[_g_ea] = @SUM@
                _g_active.append(_tnew(_AI, (_g_intention, _g_mm, _g_values, None)))
        _g_active = _tuple(_g_active)
        for _g_x in _g_sums.values():
            if _g_x - _g_x != 0.0:
                raise _Replay  # the reference path names the intentions
"""

WRITE = """\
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

ROWS = """\
        for _g_kind in _g_copied:
            _g_ids = _g_idents.get(_g_kind)
            if _g_ids is None:
                _g_ids = _g_idents[_g_kind] = _entities(_g_kind, _g_rows[_g_kind])
            _g_rows[_g_kind] = _tuple(_zip(_g_ids[0], _map(_Iget, _g_ids[1])))
"""
"""New rows for the types whose tables were copied (``_g_copied``)."""

APPLY = """\
        for _g_x in _D.values():
            if not @STILL@:
                break
        else:
{still}        _g_copied = _set()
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
{rows}{applied}        _g_attrs = _set(_g_pairs)
{percepts}"""

STILL_END = """\
            _g_done.update(_g_ach)
            yield _g_made_step, None
            return
"""
"""The end of a run in which nothing changes any more."""

WIDE_STILL = """\
            if not ({moving}):
                _g_done.update(_g_ach)
                yield _g_made_step, None
                return
"""
"""That end, in a loop over wide types: unless some column still changes."""

WIDE_APPLIED = """\
        _C{hex}, _g_cp = _CD{hex}.applied(_C{hex})
        _g_pairs += _g_cp
"""
"""A wide type's columns after its changes; the pairs changed join the others."""

PERCEPTS = """\
        _g_percepts = _Percepts(_g_rows, _g_tables)
"""

WIDE_PERCEPTS = """\
        _g_percepts = _column_percepts(_g_rows, _g_tables, ({columns}))
        _g_SR, _g_ST = _g_rows, _g_tables
"""

INFER_GENERAL = """\
        _g_following = _g_infer(_g_percepts, _g_state, (_g_kinds, _g_attrs))
"""

END = """\
        _g_done.update(_g_ach)
        yield _g_made_step, _g_following
        _g_state = _g_following
        _g_index += 1
"""


STEP = """\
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


def with_rules(source: str) -> str:
    """`source` with each ``@RULE@`` mark written as `pugu.mind.semantics` says."""
    for mark, text in RULES.items():
        source = source.replace(f"@{mark}@", text)
    return source


RULES = {
    "REACHED": semantics.SATISFIED.format(
        veracity=f"(({semantics.NEGATED.format(veracity='_g_ver')}) "
        "if _g_neg else _g_ver)",
        threshold="_th",
    ),
    "HELD": semantics.HELD.format(row="_g_q"),
    "SUM": semantics.ADDED.format(old="_g_sget(_g_ea, 0.0)", value="_g_x"),
    "CAP_LOW": semantics.CAPPED_LOW.format(value="_g_x", low="_g_low"),
    "CAP_HIGH": semantics.CAPPED_HIGH.format(value="_g_x", high="_g_high"),
    "SAME_WRITTEN": semantics.SAME_FLOAT.format(old="_g_old", new="_g_x"),
    "STILL": semantics.STILL_TEXT.format(change="_g_x"),
    "TOTAL": semantics.ADDED.format(old="_g_old", value="_g_x"),
    "SAME_TOTAL": semantics.SAME_FLOAT.format(old="_g_old", new="_g_total"),
}
"""The architecture's rules the loop's templates mark (``@NAME@``)."""


def locals_text() -> str:
    """The prologue lines that set the loop's locals from its argument."""
    return "".join(f"    {local} = _g_args.{field}\n" for local, field in LOCALS)
