"""An ablation multirun laid out like the paper's table (Markdown and LaTeX).

Row order, labels and switch columns come from `uad.ablations.TABLES`; every cell is the mean ± std
over the row's seeds (`uad.ablations.seeds`). Columns are the paper's: NoAvg L2 / collision at
1/2/3 s and Avg (Tab. 1: NoAvg, TemAvg and the ego-status block; Tab. 7: per command), then the
same-input baseline (its name, Avg L2, Avg collision: the non-visual baseline reading the run's own
non-camera inputs, scored in the same evaluation), the number of seeds, logged training terms where the
table asks for them (Tab. 4: L_drm) and FPS where the paper has it. In the per-command layout the
same-input baseline is one extra row after each row. Every baseline row of the first finished row
follows the table, in every block, unless `baseline` is off.
"""

from __future__ import annotations

from pathlib import Path

from uad.ablations import Table
from uad.ablations.jobs import Job
from uad.ablations.paired import compare
from uad.ablations.seeds import (
    Status,
    baseline_rows,
    row_metrics,
    same_input_metrics,
    sample_counts,
    seed_cell,
    train_term_cell,
)
from uad.metrics.tables import command_table, format_cell, latex_table, lookup, protocol_table

NOAVG_KEYS = ("noavg/l2_", "noavg/col_")  # the ablation tables' columns (no point-collision, no int)
SAME_INPUT_HEAD = ("Same-input baseline", "its L2 Avg", "its Col. Avg")
COMMANDS = (("", "Overall"), ("straight", "go straight"), ("left", "turn left"), ("right", "turn right"))


def same_input_cells(jobs, l2_key: str = "noavg/l2_avg", col_key: str = "noavg/col_avg", tex=False) -> list:
    """The three same-input columns of one row: baseline name, its Avg L2, its Avg collision."""
    title, metrics = same_input_metrics(jobs)
    values = [lookup(metrics, k) for k in (l2_key, col_key)]
    return [title or metrics.status, *(format_cell(v, 2, tex) for v in values)]


def _trail(
    table: Table, jobs: dict, specs, extra: int, fps: dict, l2="noavg/l2_avg", col="noavg/col_avg", tex=False
):
    same = [same_input_cells(jobs.get(r.key), l2, col, tex) for r in specs] + [["-"] * 3] * extra
    trail = {h: [cells[i] for cells in same] for i, h in enumerate(SAME_INPUT_HEAD)}
    trail["Seeds"] = [seed_cell(jobs.get(r.key)) for r in specs] + ["-"] * extra
    for term in table.train_terms:
        trail[f"L_{term} (train)"] = [train_term_cell(jobs.get(r.key), term, tex) for r in specs] + [
            "-"
        ] * extra
    if table.fps:
        trail["FPS"] = [fps.get(r.key, "-") for r in specs] + ["-"] * extra
    return trail


def render(table: Table, jobs: dict[str, list[Job]], fps: dict[str, str], baseline: bool) -> tuple[str, str]:
    """(Markdown, LaTeX) of the table in the paper's layout; `baseline` appends the baseline rows."""
    extra = baseline_rows(jobs) if baseline else {}
    if table.layout == "main":
        return main_layout(table, jobs, fps, extra)
    if table.layout == "command":
        counts = sample_counts(jobs)
        rows = {}
        for r in table.rows:
            rows[r.name] = row_metrics(jobs.get(r.key), ("",), counts)
            title, metrics = same_input_metrics(jobs.get(r.key))
            rows[f"{r.name}: {title or 'same-input baseline'} (same inputs)"] = metrics
        md = command_table({**rows, **extra})
        return md, markdown_to_latex(md, table)
    pad = [""] * len(extra)
    lead = {h: [r.cells[i] for r in table.rows] + pad for i, h in enumerate(table.header)}
    rows = {r.name: row_metrics(jobs.get(r.key), NOAVG_KEYS) for r in table.rows}
    rows.update({name: {k: v for k, v in m.items() if k.startswith(NOAVG_KEYS)} for name, m in extra.items()})
    trail = _trail(table, jobs, table.rows, len(extra), fps)
    md = protocol_table(rows, "uniad", row_header=table.row_header, lead=lead, trail=trail)
    tex_lead = {h: [_tex_cell(c) for c in cells] for h, cells in lead.items()}
    tex_trail = _trail(table, jobs, table.rows, len(extra), fps, tex=True)
    tex = latex_table(
        rows, "uniad", table.row_header, table.caption, table.label, lead=tex_lead, trail=tex_trail
    )
    return md + "\n", tex


def _diamond(metrics: dict) -> dict:
    """The paper's ⋄ rows: TemAvg L2 beside the BEV-Planner collision (in the temavg columns)."""
    if isinstance(metrics, Status):
        return metrics
    moved = {
        k.replace("bevplanner/col_", "temavg/col_"): v for k, v in metrics.items() if "bevplanner/col_" in k
    }
    return {**metrics, **moved}


def main_layout(table: Table, jobs: dict, fps: dict[str, str], extra: dict | None = None) -> tuple[str, str]:
    """Tab. 1: NoAvg block (UAD-Tiny, UAD), TemAvg block (UAD‡), ego-status block (UAD‡⋄); each block
    followed by the `extra` (baseline) rows in its own columns."""
    extra = extra or {}
    tiny, uad, ego = table.rows
    every = ("noavg/", "temavg/", "bevplanner/")
    m = {r.key: row_metrics(jobs.get(r.key), keep=every) for r in table.rows}
    blocks = [
        (
            "NoAvg (UniAD protocol)",
            "uniad",
            {tiny.name: m[tiny.key], uad.name: m[uad.key]},
            [tiny, uad],
            False,
        ),
        ("TemAvg (ST-P3 / VAD protocol)", "temavg", {"UAD‡ (Ours)": m[uad.key]}, [uad], False),
        (
            "Ego status: TemAvg L2, BEV-Planner collision",
            "temavg",
            {ego.name: _diamond(m[ego.key])},
            [ego],
            True,
        ),
    ]
    md, tex = [], []
    for title, protocol, rows, specs, diamond in blocks:
        key = "noavg" if protocol == "uniad" else "temavg"
        col = "bevplanner" if diamond else key
        rows.update({name: _diamond(m) if diamond else m for name, m in extra.items()})
        lead = {table.header[0]: [r.cells[0] for r in specs] + ["" for _ in extra]}
        trail = _trail(table, jobs, specs, len(extra), fps, f"{key}/l2_avg", f"{col}/col_avg")
        tex_trail = _trail(table, jobs, specs, len(extra), fps, f"{key}/l2_avg", f"{col}/col_avg", tex=True)
        md.append(f"### {title}\n\n" + protocol_table(rows, protocol, lead=lead, trail=trail) + "\n")
        tex.append(
            latex_table(rows, protocol, caption=f"{table.caption}: {title}", lead=lead, trail=tex_trail)
        )
    return "\n".join(md), "\n".join(tex)


def paired_table(table: Table, jobs: dict, n_boot: int = 2000, rng_seed: int = 0) -> str:
    """Every row minus the reference row (the full method), paired by (seed, sample token): Avg L2 and
    Avg collision (NoAvg) with 95 % bootstrap intervals; per command in the per-command layout."""
    if not table.reference:
        return ""
    ref = table.row(table.reference)
    groups = COMMANDS if table.layout == "command" else COMMANDS[:1]
    head = ["Row", "Seeds paired", "Samples"]
    for _, title in groups:
        suffix = f" {title}" if len(groups) > 1 else ""
        head += [f"ΔL2 Avg (m){suffix} [95 % CI]", f"ΔCol. Avg (%){suffix} [95 % CI]"]
    lines = ["| " + " | ".join(head) + " |", "|" + "|".join([":---"] + ["---:"] * (len(head) - 1)) + "|"]
    for r in table.rows:
        if r.key == ref.key:
            lines.append(
                f"| {r.name} ({r.key}) | reference | | " + " | ".join(["0"] * 2 * len(groups)) + " |"
            )
            continue
        cells, seeds, samples = [], "-", "-"
        for command, _ in groups:
            for metric in ("l2", "col"):
                paired = compare(jobs, r.key, ref.key, metric, command or None, n_boot, rng_seed)
                cells.append(paired.cell() if paired else "-")
                if paired and not command:
                    seeds, samples = str(len(paired.seeds)), str(paired.samples)
        lines.append(f"| {r.name} ({r.key}) | {seeds} | {samples} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _tex_cell(cell: str) -> str:
    tex = {"✓": r"\checkmark", "°": r"$^{\circ}$", "×": r"$\times$", "_": r"\_"}
    for char, escaped in tex.items():
        cell = cell.replace(char, escaped)
    return cell.replace("{", r"\{").replace("}", r"\}") if cell.startswith("{") else cell


def markdown_to_latex(md: str, table: Table) -> str:
    """booktabs version of a Markdown table (the per-command layout has no LaTeX writer of its own)."""
    lines = [ln.strip().strip("|").split("|") for ln in md.strip().splitlines()]
    head, body = lines[0], lines[2:]

    def esc(s: str) -> str:
        return s.strip().replace("%", r"\%").replace("_", r"\_").replace("±", r"$\pm$")

    out = [r"\begin{table}[t]", r"\centering", rf"\caption{{{esc(table.caption)}}}"]
    out += [rf"\begin{{tabular}}{{l|{'c' * (len(head) - 1)}}}", r"\toprule"]
    out += [" & ".join(esc(h) for h in head) + r" \\", r"\midrule"]
    out += [" & ".join(esc(c) for c in row) + r" \\" for row in body]
    out += [r"\bottomrule", r"\end{tabular}", rf"\label{{{table.label}}}", r"\end{table}"]
    return "\n".join(out) + "\n"


def shown_path(path: str) -> str:
    """`path` relative to the working directory when it lies under it (a table names the repo's
    logs/..., not the machine's absolute path), else as it is."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def job_list(table: Table, jobs: dict[str, list[Job]], multirun: Path) -> str:
    lines = ["| row | seed | job | status |", "|:---|---:|:---|:---|"]
    for r in table.rows:
        if not jobs.get(r.key):
            lines.append(f"| {r.key} | - | - | missing (not in this sweep) |")
        for job in jobs.get(r.key, []):
            if job.ignored:
                status = f"ignored: {job.ignored}"
            elif job.metrics is None:
                status = f"failed: no metrics.json {job.error}".strip()
            else:
                status = f"ok, reused from {shown_path(job.reused_from)}" if job.reused_from else "ok"
            seed = "-" if job.seed is None else job.seed
            lines.append(f"| {r.key} | {seed} | {job.path.relative_to(multirun)} | {status} |")
    return "\n".join(lines)
