"""How much each checkpoint's plan head does (`uad.model.head_activity`):

    python scripts/plan_head_units.py <run dir> [<run dir> ...] [--split val] [--batches 8]

For each training run: its data config (`config_resolved.yaml`) gives the split's first batches, its
last checkpoint the model; prints the share of live hidden units of the regression MLP and, with a
plan prior, the mean and spread over samples of the correction to the prior's plan (metres); with a
braking mode, the share of samples that take it, and of the samples labelled braking.
"""

from __future__ import annotations

import argparse
from itertools import islice
from pathlib import Path

from uad.closed_loop.agents.uad import run_model_and_data
from uad.model.head_activity import head_activity


def run_activity(run_dir: Path, split: str, batches: int) -> dict:
    model, datamodule = run_model_and_data(run_dir, "validate" if split == "val" else "test")
    loader = datamodule.val_dataloader() if split == "val" else datamodule.test_dataloader()
    return {
        "activation": model.config.planner.activation,
        "prior": model.config.planner.prior,
        **head_activity(model, islice(loader, batches)),
    }


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("runs", nargs="+", type=Path, help="train.py run directories")
    parser.add_argument("--split", choices=["val", "test"], default="val")
    parser.add_argument("--batches", type=int, default=8, help="the split's first batches measured")
    args = parser.parse_args(argv)
    print(
        "| run | activation | prior | samples | live hidden units | correction (m) | its spread over samples (m) "
        "| braking mode taken | of the braking-labelled |"
    )
    print("|---|---|---|---:|---:|---:|---:|---:|---:|")
    for run in args.runs:
        a = run_activity(run, args.split, args.batches)
        metres = {k: "n/a" if a[k] is None else f"{a[k]:.3f}" for k in ("correction_m", "correction_std_m")}
        shares = {k: "n/a" if a[k] is None else f"{a[k]:.0%}" for k in ("brake_taken", "brake_recall")}
        print(
            f"| {run} | {a['activation']} | {a['prior'] or '–'} | {a['samples']} | {a['hidden_live']:.0%} | "
            f"{metres['correction_m']} | {metres['correction_std_m']} | {shares['brake_taken']} | "
            f"{shares['brake_recall']} |"
        )


if __name__ == "__main__":
    main()
