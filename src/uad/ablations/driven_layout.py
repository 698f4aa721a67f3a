"""An ablation multirun's closed-loop tables: each row driven, beside its open-loop numbers.

Four blocks (`scripts/make_tables.py <multirun> --closed-loop <tag>`):
1. the rows: DS, RC, penalty, collisions per route km, outside lanes (mean ± std over the seeds
   driven, each seed the mean over its routes), the junction passages driven in lane per command
   (pooled over seeds), and the row's open-loop val Avg L2 / Avg collision (NoAvg, its metrics.json);
2. every row minus the reference row, paired by (seed, route) or (seed, passage), with the two-level
   bootstrap interval of `uad.ablations.paired`;
3. the paper's claims, each decided twice from the same jobs: open loop as `make_tables.py` decides
   it, closed loop on the metric `uad.ablations.driven.closed_loop_claim` reads it on;
4. Spearman's rho of open-loop Avg L2 / Avg collision with DS over every driven job (one checkpoint,
   one point), with its bootstrap interval over the checkpoints (`uad.metrics.rank_correlation`).
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from uad.ablations import Table
from uad.ablations.driven import (
    ROUTE_METRICS,
    Drive,
    closed_loop_claim,
    mean_std,
    seed_values,
    turn_cell,
)
from uad.ablations.layout import markdown_to_latex
from uad.ablations.paired import paired_difference
from uad.ablations.spec import COMMANDS
from uad.ablations.verdicts import decide, metric_name, verdict
from uad.metrics.rank_correlation import rank_correlation
from uad.open_loop import MODEL_ROW

OPEN_LOOP = (("noavg/l2_avg", "Avg L2 (m), open loop"), ("noavg/col_avg", "Avg Col. (%), open loop"))
CLOSED_LOOP_NAMES = {
    "ds": "DS",
    "rc": "RC",
    "penalty": "penalty",
    "outside_share": "outside lanes",
    "col_km": "Col. per route km",
    **{f"turn_{c}": f"{c} passages in lane" for c in COMMANDS},
}


def _seed_means(drives: list[Drive] | None, metric: str) -> list[float]:
    return [float(v.mean()) for _, v in seed_values(drives, metric).values() if len(v)]


def _open_loop_cell(drives: list[Drive] | None, key: str) -> str:
    values = [d.job.metrics[MODEL_ROW].get(key) for d in drives or []]
    return mean_std([v for v in values if v is not None])


def rows_table(table: Table, drives: dict[str, list[Drive]]) -> str:
    head = [table.row_header, *table.header, "Seeds driven"]
    head += [CLOSED_LOOP_NAMES[m] for m in ROUTE_METRICS]
    head += [f"{c} in lane" for c in COMMANDS] + [title for _, title in OPEN_LOOP]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join([":---"] + ["---:"] * (len(head) - 1)) + "|"]
    for row in table.rows:
        d = drives.get(row.key)
        cells = [row.name, *row.cells, str(len(d)) if d else "not driven"]
        cells += [mean_std(_seed_means(d, m)) for m in ROUTE_METRICS]
        cells += [turn_cell(d, c) for c in COMMANDS] + [_open_loop_cell(d, k) for k, _ in OPEN_LOOP]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def paired_rows(table: Table, drives: dict, n_boot: int, rng_seed: int) -> str:
    """Every row minus the reference: DS, collisions per route km and each command's passages."""
    if not table.reference:
        return ""
    metrics = ("ds", "col_km", *(f"turn_{c}" for c in COMMANDS))
    head = ["Row", "Seeds paired"] + [f"Δ {CLOSED_LOOP_NAMES[m]} [95 % CI]" for m in metrics]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join([":---"] + ["---:"] * (len(head) - 1)) + "|"]
    ref = drives.get(table.reference)
    for row in table.rows:
        if row.key == table.reference:
            lines.append(f"| {row.name} ({row.key}) | reference | " + " | ".join(["0"] * len(metrics)) + " |")
            continue
        cells, seeds = [], "-"
        for metric in metrics:
            paired = paired_difference(
                seed_values(drives.get(row.key), metric), seed_values(ref, metric), n_boot, rng_seed
            )
            cells.append(paired.cell() if paired else "-")
            if paired and metric == "ds":
                seeds = str(len(paired.seeds))
        lines.append(f"| {row.name} ({row.key}) | {seeds} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def claims_rows(table: Table, jobs: dict, drives: dict, n_boot: int, rng_seed: int) -> tuple[str, str]:
    """The claims table and a line counting the verdicts open and closed loop."""
    if not table.claims:
        return "", ""
    lines = [
        "| Claim (paper) | Comparison | Open loop: Δ [95 % CI] | verdict | Closed loop: metric | expected "
        "| Δ [95 % CI] | Δ per seed | verdict |",
        "|:---|:---|---:|:---|:---|:---:|---:|---:|:---|",
    ]
    tally = {"open": Counter(), "closed": Counter()}
    for claim, open_paired, open_verdict in decide(table, jobs, n_boot, rng_seed):
        metric, sign = closed_loop_claim(claim)
        paired = paired_difference(
            seed_values(drives.get(claim.row), metric),
            seed_values(drives.get(claim.against), metric),
            n_boot,
            rng_seed,
        )
        closed_verdict = verdict(paired, sign)
        tally["open"][open_verdict] += 1
        tally["closed"][closed_verdict] += 1
        open_metric = metric_name(claim.metric) + (f", {claim.command}" if claim.command else "")
        lines.append(
            f"| {claim.text} | {claim.row} vs {claim.against} | "
            f"{open_paired.cell() if open_paired else '-'} ({open_metric}) | {open_verdict} | "
            f"{CLOSED_LOOP_NAMES[metric]} | {'> 0' if sign > 0 else '< 0'} | "
            f"{paired.cell() if paired else '-'} | {paired.per_seed_cell() if paired else '-'} | **{closed_verdict}** |"
        )

    def count(c: Counter) -> str:
        return ", ".join(
            f"{c[v]} {v}" for v in ("reproduced", "contradicted", "inconclusive", "not measured")
        )

    total = f"Claims: closed loop {count(tally['closed'])}; open loop (the same jobs) {count(tally['open'])}."
    return "\n".join(lines) + "\n", total


def correlation_rows(drives: dict, n_boot: int, rng_seed: int) -> str:
    """Spearman's rho of each open-loop metric with DS over every driven job of the table."""
    points = [
        (d.job.metrics[MODEL_ROW], float(np.mean([r["ds"] for r in d.routes])))
        for row in drives.values()
        for d in row
    ]
    lines = ["| open-loop metric | rho with DS [95 % CI] (checkpoints) |", "|:---|---:|"]
    for key, title in OPEN_LOOP:
        pairs = [(m[key], ds) for m, ds in points if m.get(key) is not None]
        if len(pairs) < 3:
            lines.append(f"| {title} | - (fewer than 3 checkpoints) |")
            continue
        x, y = np.array(pairs).T
        if np.ptp(x) == 0 or np.ptp(y) == 0:
            lines.append(f"| {title} | - (the same value at every checkpoint: no ranks) |")
            continue
        lines.append(f"| {title} | {rank_correlation(x, y, n_boot, rng_seed).cell()} |")
    return "\n".join(lines) + "\n"


def render_closed_loop(
    table: Table, jobs: dict, drives: dict, n_boot: int = 2000, rng_seed: int = 0
) -> tuple[str, str, str]:
    """(rows Markdown, the whole Markdown, the rows' LaTeX)."""
    rows = rows_table(table, drives)
    parts = [rows]
    paired = paired_rows(table, drives, n_boot, rng_seed)
    if paired:
        ref = table.row(table.reference)
        parts.append(f"### Paired differences against {ref.name} ({ref.key}), closed loop\n\n{paired}")
    claims, total = claims_rows(table, jobs, drives, n_boot, rng_seed)
    if claims:
        parts.append(f"### The paper's claims, open and closed loop\n\n{claims}\n{total}\n")
    parts.append(
        f"### Open loop against closed loop, over this table's checkpoints\n\n{correlation_rows(drives, n_boot, rng_seed)}"
    )
    return rows, "\n".join(parts), markdown_to_latex(rows, table)
