"""The learned non-visual baselines at smaller training budgets, on the synthetic town:

    python scripts/baseline_budget.py [--budgets 600x2,1200x2,2400x2,600x256,3000x256] [--seed 42] [--scenes 48,8]

Each budget is steps x batch (the default fit is 3000x256; `make train` trains UAD for 600 steps of
batch 2, i.e. 1,200 samples). Prints NoAvg Avg L2 / Avg collision, overall and per command, on val:
what ego state alone reaches with as much training data as the camera model saw.
"""

from __future__ import annotations

import argparse

from uad.baselines import BASELINES
from uad.baselines.score import budget_rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--budgets", default="600x2,1200x2,2400x2,600x256,3000x256")
    parser.add_argument("--names", default="ego_motion_mlp,ego_state_mlp")
    parser.add_argument("--seed", type=int, default=42)
    parser.add_argument("--split", default="val")
    parser.add_argument(
        "--scenes", default="48,8", help="train and evaluated scenes (experiment=synthetic's)"
    )
    args = parser.parse_args()
    budgets = [tuple(int(v) for v in b.split("x")) for b in args.budgets.split(",")]
    train_scenes, split_scenes = (int(v) for v in args.scenes.split(","))
    scenes = {"train": train_scenes, args.split: split_scenes}
    rows = budget_rows(budgets, args.names.split(","), seed=args.seed, split=args.split, num_scenes=scenes)
    print(f"## Learned baselines by training budget ({args.split}, NoAvg, seed {args.seed})\n")
    print(
        "| baseline | steps x batch | samples | Avg L2 (m) | Avg col. (%) | straight L2 | left L2 | right L2 |"
    )
    print("|---|---|---:|---:|---:|---:|---:|---:|")
    for (name, steps, batch), r in rows.items():
        cells = [r["noavg/l2_avg"], r["noavg/col_avg"]] + [
            r[f"{c}/noavg/l2_avg"] for c in ("straight", "left", "right")
        ]
        print(
            f"| {BASELINES[name].title} | {steps} x {batch} | {steps * batch:,} | "
            + " | ".join(f"{v:.2f}" for v in cells)
            + " |"
        )


if __name__ == "__main__":
    main()
