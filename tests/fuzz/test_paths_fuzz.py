"""The generated simulation loop against the general path, on mutated problems.

`harness.paths_target` plans and simulates each mutated rover problem in
the knowledge base's generated loop and again with the general path forced;
plans, traces, trajectories and errors must be the same (a difference is a
`harness.Divergence`, a finding). ``fuzz/campaign.py --target paths`` runs
the same loop for longer.
"""

from __future__ import annotations

from fuzz.runner import run_campaign


def test_mutated_problems_plan_and_simulate_alike_on_both_paths(
    general_cycles: list[int],
) -> None:
    report = run_campaign("paths", 300, seed=20261215)
    assert report.inputs == 300
    assert not report.findings, "\n\n".join(
        f"{f.signature}\n{f.text[:2000]}\n{f.details}" for f in report.findings[:3]
    )
    compared = sum(n for outcome, n in report.outcomes.items() if outcome[:2] == "ok")
    assert compared > 30  # enough inputs load to be compared
    assert len(general_cycles) > 1000  # the general path did run (it is forced)
