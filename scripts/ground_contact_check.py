"""How well the ground-contact label and head place objects (`uad.labels.ground_contact`, `uad.model.ground_contact`):

    python scripts/ground_contact_check.py [--split val] [--samples 40]                  # the label's geometry
    python scripts/ground_contact_check.py --run <run dir> [--batches 40] [--thresholds 0.3 0.5 0.7]
    python scripts/ground_contact_check.py --run <run dir> --batches 80 --calibrate 0.05      # the stop's threshold

Without `--run`: the synthetic town's perfect 2D boxes (`gt_boxes_2d`) of the driving rig, each bottom
edge back-projected to the ground, against the object's 3D box: how far the edge's mid point lies from
the box's footprint (0 inside it), per distance from the ego. With `--run` (a train.py run of a model
with the head): over the split's first batches, the head's AP and AUROC per BEV cell against the label
its training read (the ROIs of the run's data), and, per stop threshold, the share of samples whose plan
the stop cuts (anywhere, and inside its first second, what sets the controller's speed) and the share of
the cut ones where the expert brakes for an obstacle (the sample's `braking` flag, as the train records'
"val braking" rows).

`--calibrate <share>` sets a checkpoint's stop threshold by a rule fixed before any drive: the highest
threshold of the grid 0.05, 0.10, ..., 0.95 at which the stop cuts at least `share` of the split's plans
inside their first second (`uad.closed_loop.stop_calibration`; `experiment=driving_contact` writes it
into its run after the fit, `uad.closed_loop.drive_settings`). It prints the table on that grid and a last
line `calibrated stop threshold: <p>` to pass as `+uad_model.ground_contact.stop_threshold=<p>`.
"""

from __future__ import annotations

import argparse
from itertools import islice
from pathlib import Path

import numpy as np
import torch

RANGES = ((0, 10), (10, 20), (20, 30), (30, 60))


def footprint_distance(point: torch.Tensor, box: torch.Tensor) -> float:
    """Metres from a ground point (x, y) to a 3D box's footprint (x y z l w h yaw); 0 inside it."""
    c, s = torch.cos(box[6]), torch.sin(box[6])
    d = point - box[:2]
    local = torch.stack([c * d[0] + s * d[1], -s * d[0] + c * d[1]])  # along, across the box
    excess = (local.abs() - box[3:5] / 2).clamp(min=0)
    return float(excess.norm())


def label_geometry(split: str, samples: int, image_size) -> list[str]:
    from uad.data.synthetic import SyntheticTownDataset
    from uad.labels.ground_contact import ground_points

    data = SyntheticTownDataset(split=split, image_size=tuple(image_size), rig="stp3", raster_splits=())
    ground_z = -data.rig.lidar_height
    rows = []  # (range of the box, distance of its edge to its footprint)
    for i in np.linspace(0, len(data) - 1, samples).astype(int):
        sample = data[int(i)]
        boxes_2d, boxes_3d = sample["gt_boxes_2d"], sample["gt_boxes_3d"]
        xy, valid = ground_points(boxes_2d["boxes"], boxes_2d["cam"], sample["lidar2img"][-1], ground_z, 5)
        index = {int(k): j for j, k in enumerate(boxes_3d["instance"])}
        for m in range(len(xy)):
            j = index.get(int(boxes_2d["instance"][m]))
            if j is None or not valid[m, 2]:
                continue
            box = boxes_3d["boxes"][j]
            rows.append((float(box[:2].norm()), footprint_distance(xy[m, 2], box)))
    table = np.array(rows)
    out = [
        f"{split} split, {samples} samples, rig stp3 at {image_size[0]} x {image_size[1]}: each perfect 2D box's "
        "bottom-edge mid point on the ground against its object's 3D footprint",
        "",
        "| object range (m) | boxes | distance to its footprint (m), median | 90th percentile |",
        "|---|---:|---:|---:|",
    ]
    for lo, hi in RANGES:
        d = table[(table[:, 0] >= lo) & (table[:, 0] < hi), 1]
        if len(d):
            out.append(f"| {lo}-{hi} | {len(d)} | {np.median(d):.2f} | {np.percentile(d, 90):.2f} |")
    return out


def head_quality(
    run_dir: Path, split: str, batches: int, thresholds, calibrate: float | None = None
) -> list[str]:
    from torchmetrics.classification import BinaryAUROC, BinaryAveragePrecision

    from uad.closed_loop.agents.uad import run_model_and_data
    from uad.closed_loop.stop_calibration import calibrated_threshold, stop_cuts
    from uad.metrics.breakdown import flags_of

    model, datamodule = run_model_and_data(run_dir, "validate" if split == "val" else "test")
    if model.contact is None:
        raise ValueError(
            f"{run_dir}: its model has no ground-contact head (model.ground_contact.enabled=false)"
        )
    loader = datamodule.val_dataloader() if split == "val" else datamodule.test_dataloader()
    ap, auroc = BinaryAveragePrecision(thresholds=200), BinaryAUROC(thresholds=200)
    cut = {p: [] for p in thresholds}
    early = {p: [] for p in thresholds}
    braking, positives, cells = [], 0, 0
    with torch.no_grad():
        for batch in islice(loader, batches):
            out = model(batch)
            prob = torch.sigmoid(out["contact_logit"])  # (B, G, H, W)
            target = model.contact.targets(batch["rois"], batch["lidar2img"]).long()
            ap.update(prob.flatten(), target.flatten())
            auroc.update(prob.flatten(), target.flatten())
            positives, cells = positives + int(target.sum()), cells + target.numel()
            braking.append(flags_of(batch, "braking"))
            for p, (anywhere, inside) in stop_cuts(model, out, thresholds).items():
                cut[p].append(anywhere)
                early[p].append(inside)
    braking = torch.cat(braking)
    out = [
        f"{run_dir}, {split} split, first {batches} batches ({len(braking)} samples): contact cells "
        f"{positives / cells:.2%} of the map (all groups)",
        "",
        f"per cell and group: AP {float(ap.compute()):.3f}, AUROC {float(auroc.compute()):.3f}; "
        f"the stop heeds {model.config.ground_contact.stop_groups}",
        "",
        f"the expert brakes for an obstacle on {float(braking.float().mean()):.0%} of the samples",
        "",
        "| stop threshold | plans cut | cut inside 1 s | of those, the expert brakes | braking samples cut inside 1 s |",
        "|---:|---:|---:|---:|---:|",
    ]
    early_shares = []
    for p in thresholds:
        c, e = torch.cat(cut[p]), torch.cat(early[p])
        early_shares.append(float(e.float().mean()))
        precision = f"{float(braking[e].float().mean()):.0%}" if e.any() else "n/a"
        recall = f"{float(e[braking].float().mean()):.0%}" if braking.any() else "n/a"
        out.append(
            f"| {p} | {float(c.float().mean()):.0%} | {float(e.float().mean()):.0%} | {precision} | {recall} |"
        )
    if calibrate is not None:
        chosen = calibrated_threshold(thresholds, early_shares, calibrate)
        if chosen is None:
            raise ValueError(
                f"{run_dir}: no threshold of {list(thresholds)} cuts {calibrate:.0%} of the plans inside 1 s"
            )
        out += ["", f"calibrated stop threshold: {chosen} (cuts at least {calibrate:.0%} inside 1 s)"]
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--run", type=Path, help="a train.py run directory of a model with the head")
    parser.add_argument("--split", choices=["val", "test"], default="val")
    parser.add_argument("--samples", type=int, default=40, help="samples of the label geometry")
    parser.add_argument("--image-size", type=int, nargs=2, default=[64, 112], metavar=("H", "W"))
    parser.add_argument(
        "--batches", type=int, default=40, help="the split's first batches the head is scored on"
    )
    parser.add_argument("--thresholds", type=float, nargs="+", default=[0.3, 0.5, 0.7])
    parser.add_argument(
        "--calibrate",
        type=float,
        default=None,
        metavar="SHARE",
        help="print the stop threshold of the rule (on the grid 0.05..0.95, replacing --thresholds)",
    )
    args = parser.parse_args(argv)
    if args.calibrate is not None and not 0 < args.calibrate < 1:
        raise SystemExit(f"ground_contact_check: --calibrate {args.calibrate} must be a share in (0, 1)")
    from uad.closed_loop.stop_calibration import CALIBRATION_GRID

    if args.run is None:
        lines = label_geometry(args.split, args.samples, args.image_size)
    else:
        thresholds = CALIBRATION_GRID if args.calibrate is not None else args.thresholds
        lines = head_quality(args.run, args.split, args.batches, thresholds, args.calibrate)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
