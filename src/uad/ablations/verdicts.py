"""The paper's claims about a table (`uad.ablations.claims`), decided from the numbers alone.

A claim says the paired difference `row - against` of a metric has a sign. From its 95 % bootstrap
interval (`uad.ablations.paired`): the interval lies entirely on the expected side of 0 ->
"reproduced"; entirely on the other side -> "contradicted"; it contains 0 -> "inconclusive" (the
numbers cannot tell the effect from sampling noise). A claim whose rows lack per-sample results
(missing or failed jobs, or metrics written before per_sample.npz) is "not measured".
"""

from __future__ import annotations

from uad.ablations import Claim, Table
from uad.ablations.paired import Paired, compare

REPRODUCED, CONTRADICTED, INCONCLUSIVE, NOT_MEASURED = (
    "reproduced",
    "contradicted",
    "inconclusive",
    "not measured",
)
METRIC_NAMES = {"l2": "Avg L2 (m)", "col": "Avg Col. (%)"}


def verdict(paired: Paired | None, sign: int) -> str:
    if paired is None:
        return NOT_MEASURED
    if paired.low > 0:
        observed = 1
    elif paired.high < 0:
        observed = -1
    else:
        return INCONCLUSIVE
    return REPRODUCED if observed == sign else CONTRADICTED


def metric_name(metric: str) -> str:
    if metric in METRIC_NAMES:
        return METRIC_NAMES[metric]
    quantity, horizon = metric.split("_")
    return f"{'L2' if quantity == 'l2' else 'Col.'} {horizon} ({'m' if quantity == 'l2' else '%'})"


def decide(
    table: Table, jobs: dict, n_boot: int = 2000, rng_seed: int = 0
) -> list[tuple[Claim, Paired | None, str]]:
    out = []
    for claim in table.claims:
        paired = compare(jobs, claim.row, claim.against, claim.metric, claim.command, n_boot, rng_seed)
        out.append((claim, paired, verdict(paired, claim.sign)))
    return out


def claims_table(table: Table, jobs: dict, n_boot: int = 2000, rng_seed: int = 0) -> str:
    """Markdown: each claim, the rows it compares, the measured difference and interval, the verdict."""
    if not table.claims:
        return ""
    lines = [
        "| Claim (paper) | Comparison | Metric | Expected | Measured Δ [95 % CI] | Seeds | Δ per seed | Verdict |",
        "|:---|:---|:---|:---:|---:|---:|---:|:---|",
    ]
    for claim, paired, result in decide(table, jobs, n_boot, rng_seed):
        a, b = table.row(claim.row), table.row(claim.against)
        rows = f"{a.name} ({a.key}) vs {b.name} ({b.key})"
        metric = metric_name(claim.metric) + (f", {claim.command} only" if claim.command else "")
        expected = "< 0" if claim.sign < 0 else "> 0"
        measured = paired.cell() if paired else "-"
        seeds = str(len(paired.seeds)) if paired else "-"
        per_seed = paired.per_seed_cell() if paired else "-"
        lines.append(
            f"| {claim.text} | {rows} | {metric} | {expected} | {measured} | {seeds} | {per_seed} | **{result}** |"
        )
    return "\n".join(lines) + "\n"
