"""An ablation multirun laid out like the paper's table (`scripts/make_tables.py` is its command line).

Each job dir `<dir>/<num>/` names its row in `.hydra/overrides.yaml` (`+rows/<table>=<row>`); the row
order, labels and switch columns come from `uad.ablations.TABLES`. Every row of the paper's table is
printed: a row whose job left no `metrics.json` reads "failed" (the reason from its log when there is
one), a row no job ran reads "missing". Columns are the paper's: NoAvg L2 / collision at 1/2/3 s and
Avg (Tab. 1: NoAvg, TemAvg and the ego-status block; Tab. 7: per command), plus FPS where the paper has
it. FPS is measured here, not in training: each job's resolved model config is rebuilt with random
weights and timed with the latency benchmark (batch 1, one frame, the example rig), so all rows of a
table are timed on one machine.

Same-input baseline: beside each row, the Avg L2 / Avg collision of the non-visual baseline that reads
that run's own non-camera inputs (`uad.baselines.same_input_baseline`, scored in the same evaluation
pass; rows of one table may differ in inputs, e.g. Tab. 1's ego-status row). In the protocol and
main layouts these are three trailing columns (its name, L2 Avg, Col. Avg, in the block's protocol);
in the per-command layout (Tab. 7) one extra row after each row. A job whose metrics.json predates
the baselines package shows "-". Every baseline row of the first finished job (they do not depend on
the row's model) follows the table's rows, in every block; `--no-baseline` leaves them out.
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass
from pathlib import Path

import yaml

from uad.ablations import Table, table_of
from uad.evaluation import MODEL_ROW, Evaluation, read_metrics
from uad.metrics.tables import command_table, latex_table, protocol_table

NOAVG_KEYS = ("noavg/l2_", "noavg/col_")  # the ablation tables' columns (no point-collision, no int)
SAME_INPUT_HEAD = ("Same-input baseline", "its L2 Avg", "its Col. Avg")


@dataclass
class Job:
    path: Path
    row: str
    evaluation: Evaluation | None  # from metrics.json; None = the job failed
    error: str = ""

    @property
    def metrics(self) -> dict | None:
        """{row name: flat metrics}, None for a failed job."""
        return None if self.evaluation is None else self.evaluation.rows


class Status(dict):
    """A row without numbers: every metric cell reads the status; sample counts (a property of the
    split, the same for every job) come from a job that finished, for headers that show them."""

    def __init__(self, status: str, counts: dict | None = None):
        super().__init__()
        self.status, self.counts = status, counts or {}

    def get(self, key, default=None):
        return self.counts.get(key) if _is_count(key) else self.status


def _is_count(key: str) -> bool:
    return key.rsplit("/", 1)[-1].startswith("n")


def find_jobs(multirun: Path) -> tuple[Table, dict[str, Job]]:
    """The table this multirun sweeps and its jobs by row key (first job per row wins)."""
    if not multirun.is_dir():
        raise SystemExit(f"make_tables: {multirun} is not a directory")
    found, tables = {}, set()
    dirs = sorted(
        (p for p in multirun.iterdir() if p.is_dir() and p.name.isdigit()), key=lambda p: int(p.name)
    )
    for job_dir in dirs:
        overrides_file = job_dir / ".hydra" / "overrides.yaml"
        if not overrides_file.is_file():
            continue
        rows = [o.lstrip("+").split("=", 1) for o in yaml.safe_load(overrides_file.read_text()) or []]
        rows = [(k.split("/", 1)[1], v) for k, v in rows if k.startswith("rows/")]
        if len(rows) != 1:
            raise SystemExit(
                f"make_tables: {overrides_file} names {len(rows)} '+rows/<table>=<row>' overrides, need 1"
            )
        table, row = rows[0]
        tables.add(table)
        if row not in found:
            found[row] = load_job(job_dir, row)
    if not found:
        raise SystemExit(
            f"make_tables: no job dir with .hydra/overrides.yaml and a +rows/<table>=<row> override in {multirun}"
        )
    if len(tables) != 1:
        raise SystemExit(f"make_tables: {multirun} mixes tables {sorted(tables)}")
    table = table_of(tables.pop())
    for key in found:
        table.row(key)  # unknown rows are an error naming the table's rows
    return table, found


def load_job(job_dir: Path, row: str) -> Job:
    metrics_file = job_dir / "metrics.json"
    if metrics_file.is_file():
        return Job(job_dir, row, read_metrics(metrics_file))
    error_file = job_dir / "error.txt"  # written by uad.train.main when the job raised
    lines = error_file.read_text(errors="replace").strip().splitlines() if error_file.is_file() else []
    error = lines[-1].strip() if lines else ""
    return Job(job_dir, row, None, error)


def measure_fps(job: Job, device: str, iters: int) -> float:
    """Inference FPS of the job's model config: random weights, batch 1, one frame, example rig."""
    import torch
    from omegaconf import OmegaConf

    from uad.benchmarks.latency import measure
    from uad.model import UAD
    from uad.model.example_batch import example_batch

    config = job.path / "config_resolved.yaml"
    cfg = OmegaConf.to_container(OmegaConf.load(config).model, resolve=True)
    cfg["backbone"].update(pretrained="none", checkpoint=None)  # timing does not depend on the weights
    if device == "auto":
        device = "cuda" if torch.cuda.is_available() else "cpu"
    torch.manual_seed(0)
    model = UAD.from_dict(cfg).eval().to(device)
    size = tuple(cfg["image_size"] or (128, 224))
    batch = example_batch(1, 1, size, cfg["bev_size"], cfg["half_range"])
    batch = {k: v.to(device) if torch.is_tensor(v) else v for k, v in batch.items()}
    times = measure(model, batch, iters=iters, warmup=1)
    total_ms = sum(sum(v) for v in times.values()) / iters
    return 1000.0 / total_ms


def row_metrics(job: Job | None, keep=NOAVG_KEYS, counts: dict | None = None) -> dict:
    if job is None:
        return Status("missing", counts)
    if job.metrics is None:
        return Status("failed", counts)
    return {k: v for k, v in job.metrics[MODEL_ROW].items() if k.startswith(keep)}


def same_input_metrics(job: Job | None) -> tuple[str | None, dict]:
    """(title, flat metrics) of the job's same-input baseline; a Status where there is none."""
    if job is None or job.evaluation is None:
        return None, Status("missing" if job is None else "failed")
    title = job.evaluation.same_input_row
    return (title, job.evaluation.rows[title]) if title else (None, Status("-"))


def same_input_cells(job: Job | None, l2_key: str = "noavg/l2_avg", col_key: str = "noavg/col_avg") -> list:
    """The three same-input columns of one row: baseline name, its Avg L2, its Avg collision."""
    title, metrics = same_input_metrics(job)
    values = [metrics.get(k) for k in (l2_key, col_key)]
    return [title or metrics.status, *(v if isinstance(v, str) else f"{float(v):.2f}" for v in values)]


def sample_counts(jobs: dict[str, Job]) -> dict:
    done = next((j.metrics[MODEL_ROW] for j in jobs.values() if j.metrics), {})
    return {k: v for k, v in done.items() if _is_count(k)}


def baseline_rows(jobs: dict[str, Job]) -> dict[str, dict]:
    """Every baseline row of the first finished job (baselines do not depend on the row's model)."""
    done = next((j.metrics for j in jobs.values() if j.metrics), {})
    return {name: metrics for name, metrics in done.items() if name != MODEL_ROW}


def render(table: Table, jobs: dict[str, Job], fps: dict[str, str], baseline: bool) -> tuple[str, str]:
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
    same = [same_input_cells(jobs.get(r.key)) for r in table.rows] + [["-"] * 3 for _ in extra]
    lead = {h: [r.cells[i] for r in table.rows] + pad for i, h in enumerate(table.header)}
    trail = {h: [cells[i] for cells in same] for i, h in enumerate(SAME_INPUT_HEAD)}
    if table.fps:
        trail["FPS"] = [fps.get(r.key, "-") for r in table.rows] + ["-" for _ in extra]
    rows = {r.name: row_metrics(jobs.get(r.key)) for r in table.rows}
    rows.update({name: {k: v for k, v in m.items() if k.startswith(NOAVG_KEYS)} for name, m in extra.items()})
    md = protocol_table(rows, "uniad", row_header=table.row_header, lead=lead, trail=trail)
    tex_lead = {h: [_tex_cell(c) for c in cells] for h, cells in lead.items()}
    tex = latex_table(rows, "uniad", table.row_header, table.caption, table.label, lead=tex_lead, trail=trail)
    return md + "\n", tex


def _diamond(metrics: dict) -> dict:
    """The paper's ⋄ rows: TemAvg L2 beside the BEV-Planner collision (in the temavg columns)."""
    if isinstance(metrics, Status):
        return metrics
    moved = {
        k.replace("bevplanner/col_", "temavg/col_"): v for k, v in metrics.items() if "bevplanner/col_" in k
    }
    return {**metrics, **moved}


def main_layout(
    table: Table, jobs: dict[str, Job], fps: dict[str, str], extra: dict | None = None
) -> tuple[str, str]:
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
        same = [same_input_cells(jobs.get(r.key), f"{key}/l2_avg", f"{col}/col_avg") for r in specs]
        same += [["-"] * 3 for _ in extra]
        rows.update({name: _diamond(m) if diamond else m for name, m in extra.items()})
        lead = {table.header[0]: [r.cells[0] for r in specs] + ["" for _ in extra]}
        trail = {h: [cells[i] for cells in same] for i, h in enumerate(SAME_INPUT_HEAD)}
        trail["FPS"] = [fps.get(r.key, "-") for r in specs] + ["-" for _ in extra]
        md.append(f"### {title}\n\n" + protocol_table(rows, protocol, lead=lead, trail=trail) + "\n")
        tex.append(latex_table(rows, protocol, caption=f"{table.caption}: {title}", lead=lead, trail=trail))
    return "\n".join(md), "\n".join(tex)


def _tex_cell(cell: str) -> str:
    tex = {"✓": r"\checkmark", "°": r"$^{\circ}$", "×": r"$\times$", "_": r"\_"}
    for char, escaped in tex.items():
        cell = cell.replace(char, escaped)
    return cell.replace("{", r"\{").replace("}", r"\}") if cell.startswith("{") else cell


def markdown_to_latex(md: str, table: Table) -> str:
    """booktabs version of a Markdown table (the per-command layout has no LaTeX writer of its own)."""
    lines = [ln.strip().strip("|").split("|") for ln in md.strip().splitlines()]
    head, body = lines[0], lines[2:]
    esc = lambda s: s.strip().replace("%", r"\%").replace("_", r"\_")  # noqa: E731
    out = [r"\begin{table}[t]", r"\centering", rf"\caption{{{esc(table.caption)}}}"]
    out += [rf"\begin{{tabular}}{{l|{'c' * (len(head) - 1)}}}", r"\toprule"]
    out += [" & ".join(esc(h) for h in head) + r" \\", r"\midrule"]
    out += [" & ".join(esc(c) for c in row) + r" \\" for row in body]
    out += [r"\bottomrule", r"\end{tabular}", rf"\label{{{table.label}}}", r"\end{table}"]
    return "\n".join(out) + "\n"


def job_list(table: Table, jobs: dict[str, Job], multirun: Path) -> str:
    lines = ["| row | job | status |", "|:---|:---|:---|"]
    for r in table.rows:
        job = jobs.get(r.key)
        if job is None:
            lines.append(f"| {r.key} | - | missing (not in this sweep) |")
        else:
            status = "ok" if job.metrics is not None else f"failed: no metrics.json {job.error}".strip()
            lines.append(f"| {r.key} | {job.path.relative_to(multirun)} | {status} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None, description: str | None = None) -> Path:
    """`scripts/make_tables.py`: write tables.md and tables.tex, print the Markdown, return its path."""
    parser = argparse.ArgumentParser(
        description=description or __doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("multirun", type=Path, help="the multirun dir (holds <num>/ job dirs)")
    parser.add_argument("--out", type=Path, default=None, help="output dir (default: the multirun dir)")
    parser.add_argument("--fps", choices=("measure", "none"), default="measure")
    parser.add_argument("--device", default="auto", help="FPS device: auto | cpu | cuda")
    parser.add_argument("--fps-iters", type=int, default=3)
    parser.add_argument(
        "--baseline",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="append every non-visual baseline row (default; --no-baseline leaves them out)",
    )
    args = parser.parse_args(argv)
    table, jobs = find_jobs(args.multirun)
    fps = {}
    if table.fps and args.fps == "measure":
        fps = {k: f"{measure_fps(j, args.device, args.fps_iters):.1f}" for k, j in jobs.items() if j.metrics}
    md, tex = render(table, jobs, fps, args.baseline)
    fps_note = (
        f"FPS: measured by make_tables.py on {args.device} (batch 1, one frame, random weights)."
        if fps
        else "FPS: not measured (-)."
    )
    same_note = (
        "Same-input baseline: the non-visual baseline that reads the run's own non-camera inputs "
        "(scored on the same samples); a row must beat it with its cameras."
    )
    text = (
        f"## {table.caption}\n\nmultirun: `{args.multirun}`; NoAvg protocol unless the block says otherwise; "
        f"L2 in m, collision in %. {same_note} {fps_note if table.fps else ''}\n\n{md}\n### Jobs\n\n"
        f"{job_list(table, jobs, args.multirun)}\n"
    )
    out = args.out or args.multirun
    out.mkdir(parents=True, exist_ok=True)
    (out / "tables.md").write_text(text)
    (out / "tables.tex").write_text(tex)
    print(text)
    return out / "tables.md"
