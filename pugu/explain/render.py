"""Explanations for people (styled lines) and for programs (one JSON object).

`render_lines` turns an `Explanation` into ``(style, text)`` lines: a
header on the run, the ranking, the top plan's motion plans with the reason
for each supporting intention and every alternative tried, the task nodes
(why each exists, what was retrieved for which goal and what became of it;
for utility-guided search, how many passes it made, and the last pass's
nodes), and the reasons there is no plan. Narrowed by ``--why``, every motion
search and node left is shown. `explanation_json` is the same content as
JSON values, with the derived answers (plan utility parts, chosen sets,
unretrieved goals) written out and the passes as their reasons.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import asdict
from typing import Any

from pugu.explain.answers import Comparison, Explanation, RankedPlan
from pugu.explain.failures import succeeded
from pugu.explain.motions import Alternative, MotionSearch, Repair, Sampled, Source
from pugu.explain.render_tasks import Line, nodes_lines


def render_lines(explanation: Explanation) -> list[Line]:
    """The whole explanation as styled lines."""
    lines = list(_header(explanation))
    lines += _ranking(explanation)
    lines += _searches(explanation)
    lines += nodes_lines(explanation)
    lines += _failures(explanation)
    lines += _simulations(explanation)
    return lines


def _header(e: Explanation) -> Iterator[Line]:
    status = e.status or "incomplete"
    yield "bold", f"{e.trace}: pugu {e.command}, {status} (trace level {e.trace_level})"
    files = ", ".join(f"{i['file']} {i['sha256'][:12]}" for i in e.inputs)
    yield "dim", f"inputs: {files}; written by pugu {e.trace_pugu_version}"
    if e.subject is not None:
        yield "bold", f"about {e.subject}"
    if not e.complete:
        yield (
            "yellow",
            (
                "incomplete trace: no run_finished event (the run was cut off or is "
                "still going); the answers cover the events so far"
            ),
        )
    if e.cut:
        yield "yellow", "the last line was cut off in the middle and was skipped"
    if not (e.plans or e.nodes or e.searches or e.simulations or e.failures):
        yield (
            "yellow",
            (
                f"the trace holds no planner or simulation events (trace level "
                f"{e.trace_level}: 'sim' keeps simulation summaries)"
            ),
        )


def _ranking(e: Explanation) -> Iterator[Line]:
    if not e.plans:
        return
    yield "", ""
    yield "bold", "Why the top plan ranks first"
    for plan in e.plans:
        yield from _plan(plan)
    if len(e.plans) == 1 and e.subject is None:
        yield "", "  it is the only plan found"
    for comparison in e.comparisons:
        yield "", f"  {comparison_text(comparison)}"


def _plan(plan: RankedPlan) -> Iterator[Line]:
    count = len(plan.motions)
    unmet = not plan.complete or bool(plan.goals_unmet)
    unfinished = ", leaves goals unachieved" if unmet else ""
    yield (
        "",
        (
            f"  plan {plan.rank}: average utility {plan.average_utility:.4f} (utility "
            f"{plan.utility:g} over {_states(plan.steps)}, {count} motion "
            f"plan{'s' if count != 1 else ''}{unfinished})"
        ),
    )
    achieved = plan.achieved
    motives = sorted({name for m in plan.motions for name in m.motives})
    if achieved or plan.positive_utility:
        via = f" (achievement motives: {', '.join(motives)})" if motives else ""
        goals = " ".join(achieved) if achieved else "no top-level goal"
        if plan.goals_undone:
            goals += f", and {' '.join(plan.goals_undone)}, later undone"
        yield "", f"    +{plan.positive_utility:g} achieving {goals}{via}"
    yield from _outcome(plan)
    by_motive: dict[str, float] = {}
    for motion in plan.motions:
        for source in motion.negative:
            by_motive[source.motive] = (
                by_motive.get(source.motive, 0.0) + source.utility
            )
    for motive, total in sorted(by_motive.items()):
        yield "", f"    {total:g} from motive {motive}"
    if not by_motive:
        yield "", "    no negative utility"


def _outcome(plan: RankedPlan) -> Iterator[Line]:
    """What holds at the plan's end (nothing for a version-1 trace)."""
    if plan.goals_held is None:
        return
    held = " ".join(plan.goals_held) or "none"
    yield "", f"    top-level goals that hold at its end: {held}"
    if plan.goals_unmet:
        yield "yellow", f"    goals unmet at its end: {' '.join(plan.goals_unmet)}"
    for goal in plan.goals_undone or ():
        by = [str(n) for n, m in enumerate(plan.motions, 1) if goal in m.achieved]
        where = f" by motion plan {', '.join(by)}" if by else ""
        yield (
            "yellow",
            f"    {goal} was achieved{where} and later undone: it does not hold at "
            "its end, so it is not counted as achieved",
        )
    if plan.negative_states:
        yield (
            "yellow",
            f"    its trajectory has {plan.negative_states} state"
            f"{'s' if plan.negative_states != 1 else ''} with negative utility",
        )


def comparison_text(c: Comparison) -> str:
    """Why plan `c.winner` ranks above plan `c.loser`, in a sentence."""
    lead = f"plan {c.winner} ranks above plan {c.loser}:"
    if c.criterion == "sampled score":
        return (
            f"{lead} a higher score in its sampled futures ({c.winner_value:.4f} "
            f"against {c.loser_value:.4f}), whatever its average utility "
            "without noise"
        )
    if c.criterion == "average utility":
        return (
            f"{lead} higher average utility ({c.winner_value:.4f} against "
            f"{c.loser_value:.4f})"
        )
    equal = "equal sampled score" if c.sampled else "equal average utility"
    if c.criterion == "states":
        return (
            f"{lead} {equal} and fewer states ({c.winner_value:g} "
            f"against {c.loser_value:g})"
        )
    return f"{lead} {equal} and states; its skills come first in the knowledge file"


def _searches(e: Explanation) -> Iterator[Line]:
    shown = e.searches
    if e.subject is None:
        wanted = [m.search for m in e.plans[0].motions] if e.plans else []
        wanted += [f.search for f in e.failures if f.search is not None]
        shown = tuple(s for s in e.searches if s.number in wanted)
    for search in shown:
        yield "", ""
        yield from _search(search)


def _search(search: MotionSearch) -> Iterator[Line]:
    yield "bold", f"Motion plan {search.number}: {' '.join(search.intentions)}"
    reached = "reached" if search.reached_target else "did not reach"
    yield (
        "",
        (
            f"  {reached} {search.target} in {_states(search.steps)}, utility "
            f"{search.utility:g} (average {search.average_utility:.4f})"
        ),
    )
    for addition in search.additions:
        if addition.repair is None:
            yield (
                "yellow",
                (f"  {addition.intention}: the trace lacks the attempt that added it"),
            )
    for repair in search.repairs:
        yield "", f"  {_attempt(search, repair)}"
        yield "dim", "    alternatives, best first:"
        for alternative in _shown(repair):
            yield "", f"      {_alternative(alternative, repair.two_step)}"
    if search.remaining:
        yield (
            "",
            "  negative utility remains: "
            + "; ".join(_source(s) for s in search.remaining),
        )
    else:
        yield "", "  no negative utility remains"


def _attempt(search: MotionSearch, repair: Repair) -> str:
    """What one repair attempt did, for the motion plan `search` built."""
    credited = search.credited(repair)
    if credited:
        verb = "was" if len(credited) == 1 else "were"
        added = f"{' and '.join(credited)} {verb} added {_why_added(repair)}"
        return added + _because_of_risk(repair)
    chosen = repair.chosen
    if chosen is not None:
        added = " ".join(chosen.added)
        return (
            f"{added} was added {_why_added(repair)}, and later replaced by the "
            "set the two-step search chose"
        )
    return f"tried {_why_tried(repair)}"


def _why_added(repair: Repair) -> str:
    if repair.two_step:
        return (
            f"by the two-step search: greedy repair had left {' '.join(repair.base)} "
            f"at average utility {repair.base_average_utility:.4f} "
            f"(utility {repair.base_utility:g} over {_states(repair.base_steps)})"
        )
    return f"to repair {_repaired(repair)}"


def _why_tried(repair: Repair) -> str:
    if repair.two_step:
        return (
            "the two-step search (sets of up to two supporting intentions); none "
            f"beat {' '.join(repair.base)} at average {repair.base_average_utility:.4f}"
        )
    unreached = (
        ""
        if any(a.reached_target for a in repair.alternatives)
        else (" (none reached the target, which an improvement must)")
    )
    return f"to repair {_repaired(repair)}; no candidate improved on it{unreached}"


def _repaired(repair: Repair) -> str:
    parts = []
    if repair.source_utility is not None:
        parts.append(f"utility {repair.source_utility:g}")
    if repair.source_step is not None:
        parts.append(f"from step {repair.source_step}")
    cost = f" ({', '.join(parts)})" if parts else ""
    run = (
        f"the run of {' '.join(repair.base)} (utility {repair.base_utility:g} "
        f"over {_states(repair.base_steps)})"
    )
    risk = _risk(repair.base_sampled, repair.source)
    if risk and not parts:
        return (
            f"the risk of {repair.source}: {risk} of {run}, though not in "
            "its deterministic run"
        )
    text = f"the negative utility of {repair.source}{cost} in {run}"
    return f"{text}; {risk}" if risk else text


def _because_of_risk(repair: Repair) -> str:
    """Why the chosen set beat one as good without noise: its sampled futures."""
    chosen = repair.chosen
    if chosen is None or chosen.sampled is None:
        return ""
    for other in repair.alternatives:
        if other.chosen or other.sampled is None or not other.reached_target:
            continue
        if other.average_utility >= chosen.average_utility and other.sampled.negative:
            belief, futures = other.sampled.negative[0]
            return (
                f"; preferred to {' '.join(other.added)} because of risk: {belief} "
                f"in {futures} of its {other.sampled.samples} sampled futures"
            )
    return ""


def _risk(sampled: Sampled | None, belief: str) -> str:
    """``collision in 4 of 16 sampled futures``-style words, or nothing."""
    futures = sampled.futures(belief) if sampled is not None else 0
    if sampled is None or not futures:
        return ""
    return f"negative utility in {futures} of {sampled.samples} sampled futures"


def _sampled(sampled: Sampled | None) -> str:
    if sampled is None:
        return ""
    risks = "".join(
        f"; {belief} in {number} of them" for belief, number in sampled.negative
    )
    return (
        f"; expected {sampled.mean:.4f} (sd {sampled.spread:.4f}) over "
        f"{sampled.samples} sampled futures{risks}"
    )


def _shown(repair: Repair) -> list[Alternative]:
    """The alternatives worth listing: not the set the attempt started from.

    The two-step search scores the greedy result it starts from among its
    sets; that set is the attempt's base (named in its first line, and
    chosen by the greedy repair before it), not a rejected alternative.
    """
    base = tuple(repair.base)
    return [a for a in repair.alternatives if a.chosen or tuple(a.intentions) != base]


def _states(number: int) -> str:
    """``1 state``, ``84 states``."""
    return f"{number} state" if number == 1 else f"{number} states"


def _alternative(a: Alternative, whole: bool) -> str:
    """One alternative: the intentions it adds (`whole`: its supporting set)."""
    mark = "chosen  " if a.chosen else "rejected"
    added = " ".join(a.intentions[1:] if whole else a.added) or "(none)"
    reached = (
        "reached the target"
        if a.reached_target
        else f"did not reach the target ({a.ending})"
    )
    left = (
        "; still negative: " + "; ".join(_source(s) for s in a.remaining)
        if a.remaining
        else ""
    )
    return (
        f"{mark} {added}: average utility {a.average_utility:.4f} (utility "
        f"{a.utility:g} over {_states(a.steps)}), {reached}{left}"
        f"{_sampled(a.sampled)}"
    )


def _source(s: Source) -> str:
    return (
        f"{s.belief} from step {s.first_step} (motive {s.motive}, utility "
        f"{s.utility:g} over {_states(s.states)})"
    )


def _failures(e: Explanation) -> Iterator[Line]:
    if not e.failures:
        return
    yield "", ""
    if any(p.complete for p in e.plans):
        yield "bold", "Why the search stopped"
    elif e.plans:
        yield "bold", "Why no plan achieves every goal"
    else:
        yield "bold", "Why there is no plan"
    for failure in e.failures:
        where = f"node {failure.node}: " if failure.node is not None else ""
        subject = f"{failure.intention}: " if failure.intention else ""
        yield "", f"  {where}{subject}{failure.detail}"
    if not any(p.complete for p in e.plans):
        for node in e.nodes:
            for reason in node.forward:
                yield (
                    "",
                    f"  node {node.node}: the forward-chaining fallback ({reason}) "
                    "found no complete plan either",
                )


def _simulations(e: Explanation) -> Iterator[Line]:
    for number, run in enumerate(e.simulations, 1):
        yield "", ""
        yield "bold", f"Simulation {number}: {' '.join(run.intentions)}"
        yield (
            "",
            (
                f"  {run.ending} after {_states(run.steps)} (target {run.target}), "
                f"utility {run.utility:g} (average {run.average_utility:.4f})"
            ),
        )
        for source in run.negative:
            yield "", f"  negative utility: {_source(source)}"


def explanation_json(explanation: Explanation) -> dict[str, Any]:
    """The explanation as JSON values, with its derived answers written out."""
    data = asdict(explanation)
    table = {n.node: n for n in explanation.nodes}
    for plan, values in zip(explanation.plans, data["plans"], strict=True):
        values["positive_utility"] = plan.positive_utility
        values["negative_utility"] = plan.negative_utility
        values["achieved"] = list(plan.achieved)
    for node, values in zip(explanation.nodes, data["nodes"], strict=True):
        values["unretrieved"] = list(node.unretrieved)
        values["succeeded"] = succeeded(node, table)
    for search, values in zip(explanation.searches, data["searches"], strict=True):
        values["average_utility"] = search.average_utility
    data["passes"] = [p.reason for p in explanation.passes]
    return data
