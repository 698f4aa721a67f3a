"""Drive every finished job of an ablation multirun closed loop, then collect the closed-loop table:

    python scripts/drive_ablation.py <multirun dir> --tag <tag> [closed_loop.py overrides ...]
    python scripts/make_tables.py <multirun dir> --closed-loop <tag>

Each counted job that left metrics.json is driven by `scripts/closed_loop.py ckpt_path=<job>
seed=<job's seed> agent=[uad] <overrides> hydra.run.dir=<job>/<tag>` in its own process (log:
`<job>/<tag>.log`). A drive belongs to the checkpoint: a job that reused a twin (`reused.json`) drives
the twin's checkpoint into the twin's run dir, so every table that holds the same run shares one
drive. A checkpoint already driven under the tag (its `<tag>/closed_loop/summary.json` exists) is
skipped, so a stopped sweep resumes where it was. Every drive of one tag must use the same overrides:
the tag names them (e.g. `--tag cl_val_turns routes=val_turns workers=2 animate=false`). A failed drive
is reported and the others go on; the exit status is 1 when any failed.

Each run drives with its own drive settings (`<run>/drive.yaml`: the calibrated stop threshold and the
stop's release of `experiment=driving_contact`, `uad.closed_loop.drive_settings`); a run from before
them gets its file from `scripts/drive_settings.py <run>`.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from pathlib import Path

from uad.ablations.driven import drive_dir
from uad.ablations.jobs import find_jobs, finished

CLOSED_LOOP = Path(__file__).resolve().parent / "closed_loop.py"
SET_HERE = ("ckpt_path", "seed", "hydra.run.dir")  # each job's own; an override may not set them


def drive_command(job, tag: str, overrides: list[str]) -> list[str]:
    ckpt = job.reused_from or str(job.path)
    agent = [] if any(o.split("=", 1)[0].lstrip("+") == "agent" for o in overrides) else ["agent=[uad]"]
    seed = [] if job.seed is None else [f"seed={job.seed}"]  # none: the checkpoint's training seed
    return [
        sys.executable,
        str(CLOSED_LOOP),
        f"ckpt_path={ckpt}",
        *seed,
        *agent,
        *overrides,
        f"hydra.run.dir={drive_dir(job, tag)}",
    ]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("multirun", type=Path, help="the multirun dir (holds <num>/ job dirs)")
    parser.add_argument("--tag", required=True, help="the drives' folder name in each job dir")
    parser.add_argument(
        "overrides", nargs="*", help="scripts/closed_loop.py overrides (routes=..., workers=...)"
    )
    args = parser.parse_intermixed_args(argv)
    if "/" in args.tag or args.tag in ("", ".", ".."):
        raise SystemExit(f"drive_ablation: --tag {args.tag!r} must be a plain folder name")
    for override in args.overrides:
        if override.split("=", 1)[0].lstrip("+") in SET_HERE:
            raise SystemExit(
                f"drive_ablation: override {override!r} is set per job here ({', '.join(SET_HERE)})"
            )
    table, jobs = find_jobs(args.multirun)
    failed = []
    for row in table.rows:
        for job in finished(jobs.get(row.key)):
            out = drive_dir(job, args.tag)
            if (out / "closed_loop" / "summary.json").is_file():
                print(f"{row.key} seed {job.seed}: driven ({out})")
                continue
            log = out.parent / f"{args.tag}.log"
            print(f"{row.key} seed {job.seed}: driving -> {out} (log {log})", flush=True)
            with log.open("w") as handle:
                code = subprocess.call(
                    drive_command(job, args.tag, args.overrides), stdout=handle, stderr=subprocess.STDOUT
                )
            if code != 0:
                failed.append(f"{row.key} seed {job.seed}: exit {code}, see {log}")
    for line in failed:
        print(f"failed: {line}")
    print(f"next: python scripts/make_tables.py {args.multirun} --closed-loop {args.tag}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
