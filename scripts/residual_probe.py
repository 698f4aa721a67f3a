"""What the planner's inputs know of the expert's future beyond the plan prior (`uad.metrics.ridge_probe`):

    python scripts/residual_probe.py <run dir> [--train-batches 500] [--val-batches 1000]

Runs the checkpoint over the run's train and val batches and fits ridge maps, on train, from three
feature sets to the residual target (the expert's future minus the prior's plan; the future itself
without a prior): the ego inputs (ego status, target point, command), the planner's ego queries after
their attention (q, [T x C]), the sector objectness probabilities (what the pretext sees) and F_b read
at the prior plan's waypoints ([T x C], what `model.planner.path_read` gives the head). One more row
reads labels, not features: the pretext's target M (the BEV mask of the 2D boxes, label-free) at the
prior plan's waypoints, what a model that perceived M perfectly would know of the path ahead; it is
not in "all". Prints val R² for each penalty, overall and on the samples where the expert brakes for
an obstacle. The best penalty is picked on val itself, so each row is an upper bound of what a linear
head could use.
"""

from __future__ import annotations

import argparse
from itertools import islice
from pathlib import Path

import numpy as np
import torch

from uad.closed_loop.agents.uad import run_model_and_data
from uad.data.batch import model_inputs
from uad.geometry import features_at_points
from uad.metrics.ridge_probe import ridge_r2

PENALTIES = (1.0, 10.0, 100.0, 1000.0)
FEATURE_SETS = ("ego inputs", "ego queries q", "sector objectness", "F_b along the prior's plan")
MASK_ALONG_PATH = "M along the prior's plan (labels)"  # an upper bound for a pretext on the path


@torch.no_grad()
def features(model, loader, batches: int) -> dict:
    """{set name: [N, F]} + "target" [N, 2T] + "braking" bool [N] over the loader's first batches."""
    seen = {}
    hooks = [
        model.planner.norm.register_forward_hook(lambda m, i, o: seen.__setitem__("q", o)),
        model.bev_encoder.register_forward_hook(lambda m, i, o: seen.__setitem__("bev", o)),
    ]
    rows = {name: [] for name in (*FEATURE_SETS, MASK_ALONG_PATH, "target", "braking")}
    try:
        for batch in islice(loader, batches):
            out, x = model(batch), model_inputs(batch)
            prior = model.plan_prior(x) if model.plan_prior is not None else torch.zeros_like(out["traj"])
            mask = batch["gt_traj_mask"][..., None]
            ego = [x["ego_status"].flatten(1), torch.nn.functional.one_hot(x["command"], 3).float()]
            if "target_point" in x:
                ego.append(x["target_point"].flatten(1))
            rows["ego inputs"].append(torch.cat(ego, 1))
            rows["ego queries q"].append(seen["q"].flatten(1))
            rows["sector objectness"].append(out["objectness"].sigmoid().flatten(1))
            rows["F_b along the prior's plan"].append(
                features_at_points(seen["bev"], prior, model.grid).flatten(1)
            )
            mask_image = batch["bev_mask"][:, None].float()  # (B, 1, H, W) of the 2D boxes
            rows[MASK_ALONG_PATH].append(features_at_points(mask_image, prior, model.grid).flatten(1))
            rows["target"].append(((batch["gt_traj"] - prior) * mask).flatten(1))
            rows["braking"].append(torch.tensor([bool(m.get("braking", False)) for m in batch["meta"]]))
    finally:
        for hook in hooks:
            hook.remove()
    return {k: torch.cat(v).numpy().astype(np.float64 if k != "braking" else bool) for k, v in rows.items()}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("run", type=Path, help="a train.py run directory")
    parser.add_argument("--train-batches", type=int, default=500)
    parser.add_argument("--val-batches", type=int, default=1000)
    args = parser.parse_args(argv)
    model, datamodule = run_model_and_data(args.run, "fit")
    train = features(model, datamodule.train_dataloader(), args.train_batches)
    val = features(model, datamodule.val_dataloader(), args.val_batches)
    braking = val["braking"]
    print(
        f"{len(train['target'])} train samples, {len(val['target'])} val samples ({int(braking.sum())} braking)\n"
    )
    print(
        "| features | dims | "
        + " | ".join(f"val R² (λ={lam:g})" for lam in PENALTIES)
        + " | braking R², best λ |"
    )
    print("|---|---:|" + "---:|" * (len(PENALTIES) + 1))
    for name in (*FEATURE_SETS, "all", MASK_ALONG_PATH):
        pick = FEATURE_SETS if name == "all" else [name]
        x_train, x_val = (np.concatenate([d[k] for k in pick], 1) for d in (train, val))
        scores = [ridge_r2(x_train, train["target"], x_val, val["target"], lam) for lam in PENALTIES]
        best = PENALTIES[int(np.argmax(scores))]
        on_braking = (
            ridge_r2(x_train, train["target"], x_val[braking], val["target"][braking], best)
            if braking.any()
            else float("nan")
        )
        print(
            f"| {name} | {x_train.shape[1]} | "
            + " | ".join(f"{s:+.3f}" for s in scores)
            + f" | {on_braking:+.3f} |"
        )


if __name__ == "__main__":
    main()
