"""An ablation multirun collected into the paper's table (`scripts/make_tables.py` is this command line).

Each job dir `<dir>/<num>/` names its row in `.hydra/overrides.yaml` (`+rows/<table>=<row>`) and its
seed in `.hydra/config.yaml`; the row order, labels and switch columns come from
`uad.ablations.TABLES`. Every row of the paper's table is printed: a row whose jobs all left no
`metrics.json` reads "failed" (the reason from its log when there is one), a row no job ran reads
"missing". Then, for every row against the table's reference row (the full method), the paired
difference of Avg L2 and Avg collision with a 95 % bootstrap interval, and the paper's claims about
the table, each reproduced / contradicted / inconclusive; then the list of jobs. Writes tables.md and
tables.tex.

With `--closed-loop <tag>` it collects the jobs' drives instead (`scripts/drive_ablation.py <multirun>
--tag <tag>` made them): the rows driven, paired against the reference by (seed, route), the claims
decided open and closed loop, and the rank correlation of open-loop metrics with DS
(`uad.ablations.driven_layout`); written to tables_<tag>.md and tables_<tag>.tex.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from uad.ablations.driven import find_drives
from uad.ablations.driven_layout import render_closed_loop
from uad.ablations.fps import table_fps
from uad.ablations.jobs import find_jobs
from uad.ablations.layout import job_list, paired_table, render
from uad.ablations.verdicts import claims_table

METHOD = (
    "Cells: mean ± std over the row's seeds (sample std). Paired differences: row minus the reference "
    "row on the same {units}, matched by (seed, {key}); the estimate is the mean over seeds "
    "of the mean difference, the 95 % interval a two-level percentile bootstrap that draws the seeds "
    "with replacement, resamples each drawn seed's {unit} with replacement and averages the draws "
    "({n_boot} replicates, numpy RNG seed {rng_seed}; with one seed only its {unit} are resampled). "
    "Claims: reproduced / contradicted when the interval lies on the expected / the other side of 0, "
    "inconclusive when it contains 0."
)


def main(argv: list[str] | None = None) -> Path:
    """Write tables.md and tables.tex, print the Markdown, return the path of tables.md."""
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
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
    parser.add_argument("--bootstrap", type=int, default=2000, help="bootstrap replicates of each interval")
    parser.add_argument("--ci-seed", type=int, default=0, help="seed of the bootstrap's RNG")
    parser.add_argument(
        "--closed-loop",
        metavar="TAG",
        default=None,
        help="collect the drives under <job>/<TAG>/ (scripts/drive_ablation.py) instead of the open-loop table",
    )
    args = parser.parse_args(argv)
    if args.bootstrap < 100:
        raise SystemExit(
            f"make_tables: --bootstrap {args.bootstrap} is too few replicates for a 95 % interval"
        )
    table, jobs = find_jobs(args.multirun)
    if args.closed_loop:
        return closed_loop_main(args, table, jobs)
    fps = table_fps(jobs, args.device, args.fps_iters) if table.fps and args.fps == "measure" else {}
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
    method = METHOD.format(
        units="val samples", key="sample token", unit="samples", n_boot=args.bootstrap, rng_seed=args.ci_seed
    )
    parts = [
        f"## {table.caption}\n\nmultirun: `{args.multirun}`; NoAvg protocol unless the block says otherwise; "
        f"L2 in m, collision in %. {same_note} {fps_note if table.fps else ''}\n\n{md}"
    ]
    paired = paired_table(table, jobs, args.bootstrap, args.ci_seed)
    if paired:
        ref = table.row(table.reference)
        parts.append(
            f"### Paired differences against {ref.name} ({ref.key}, the full method)\n\n{method}\n\n{paired}"
        )
    claims = claims_table(table, jobs, args.bootstrap, args.ci_seed)
    if claims:
        parts.append(f"### The paper's claims\n\n{claims}")
    parts.append(f"### Jobs\n\n{job_list(table, jobs, args.multirun)}\n")
    text = "\n".join(parts)
    out = args.out or args.multirun
    out.mkdir(parents=True, exist_ok=True)
    (out / "tables.md").write_text(text)
    (out / "tables.tex").write_text(tex)
    print(text)
    return out / "tables.md"


def closed_loop_main(args, table, jobs) -> Path:
    """Write tables_<tag>.md and .tex from the jobs' drives under `args.closed_loop`."""
    tag = args.closed_loop
    drives = find_drives(jobs, tag)
    if not drives:
        raise SystemExit(
            f"make_tables: no job of {args.multirun} was driven under {tag!r} (expected "
            f"<job>/{tag}/closed_loop/uad/<route>.json; run scripts/drive_ablation.py {args.multirun} --tag {tag})"
        )
    _, md, tex = render_closed_loop(table, jobs, drives, args.bootstrap, args.ci_seed)
    method = METHOD.format(
        units="routes",
        key="route) or (seed, junction passage",
        unit="routes or passages",
        n_boot=args.bootstrap,
        rng_seed=args.ci_seed,
    )
    text = (
        f"## {table.caption}: closed loop\n\nmultirun: `{args.multirun}`, drives `<job>/{tag}/`. Route cells: "
        f"mean ± std over the seeds driven of each seed's mean over its routes; passages in lane pooled over "
        f"seeds. Open-loop cells: the same jobs' val metrics (NoAvg). {method}\n\n{md}"
        f"\n### Jobs\n\n{job_list(table, jobs, args.multirun)}\n"
    )
    out = args.out or args.multirun
    out.mkdir(parents=True, exist_ok=True)
    (out / f"tables_{tag}.md").write_text(text)
    (out / f"tables_{tag}.tex").write_text(tex)
    print(text)
    return out / f"tables_{tag}.md"
