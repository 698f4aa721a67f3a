"""Statistics of a synthetic-town split, from the simulation (no rendering needed):

    python scripts/data_stats.py [--split val] [--scenes N] [--seed S]

command shares (UniAD rule on the 3 s GT trajectory), GT objects per sample per class (within the
dataset's box range), mean expert speed, and the share of samples where the expert brakes for an
obstacle (or stands behind one), with the breakdown of what limits its speed.
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np

from uad.classes import CLASSES
from uad.data.synthetic import SyntheticTownDataset
from uad.geometry import COMMAND_NAMES


def split_statistics(dataset: SyntheticTownDataset) -> dict:
    commands, classes, reasons = Counter(), Counter(), Counter()
    speeds, braking = [], []
    for index in range(len(dataset)):
        ann = dataset.annotations(index)
        commands[COMMAND_NAMES[int(ann["command"])]] += 1
        classes.update(CLASSES[int(c)] for c in ann["gt_boxes_3d"]["label"])
        reasons[ann["meta"]["reason"]] += 1
        speeds.append(ann["meta"]["speed"])
        braking.append(ann["meta"]["braking"])
    n = len(dataset)
    return {
        "samples": n,
        "commands": {c: commands[c] / n for c in COMMAND_NAMES},
        "objects_per_sample": {c: classes[c] / n for c in CLASSES},
        "mean_speed": float(np.mean(speeds)),
        "speed_std": float(np.std(speeds)),
        "stopped": float(np.mean(np.asarray(speeds) < 0.5)),
        "braking_for_obstacle": float(np.mean(braking)),
        "limited_by": {r: reasons[r] / n for r in sorted(reasons)},
    }


def to_markdown(stats: dict, split: str) -> str:
    lines = [
        f"## synthetic town, split `{split}` ({stats['samples']} samples)",
        "",
        "| quantity | value |",
        "|---|---|",
    ]
    for c, share in stats["commands"].items():
        lines.append(f"| command {c} | {100 * share:.1f} % |")
    for c, per in stats["objects_per_sample"].items():
        lines.append(f"| {c} per sample | {per:.2f} |")
    lines.append(f"| mean expert speed | {stats['mean_speed']:.2f} m/s (std {stats['speed_std']:.2f}) |")
    lines.append(f"| expert stopped (< 0.5 m/s) | {100 * stats['stopped']:.1f} % |")
    lines.append(f"| expert brakes for an obstacle | {100 * stats['braking_for_obstacle']:.1f} % |")
    for r, share in stats["limited_by"].items():
        lines.append(f"| speed limited by {r} | {100 * share:.1f} % |")
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--split", default="val")
    parser.add_argument(
        "--scenes", type=int, default=None, help="scenes of the split (default: the config's 8/48)"
    )
    parser.add_argument("--seed", type=int, default=None, help="override the split's seed")
    args = parser.parse_args(argv)
    kwargs = {}
    if args.scenes is not None:
        kwargs["num_scenes"] = {args.split: args.scenes}
    if args.seed is not None:
        kwargs["seeds"] = {args.split: args.seed}
    if kwargs and "num_scenes" in kwargs and "seeds" not in kwargs:
        kwargs["seeds"] = {args.split: {"train": 1001, "val": 2002, "test": 3003}.get(args.split, 0)}
    if "seeds" in kwargs and "num_scenes" not in kwargs:
        kwargs["num_scenes"] = {args.split: {"train": 48}.get(args.split, 8)}
    dataset = SyntheticTownDataset(split=args.split, **kwargs)
    print(to_markdown(split_statistics(dataset), args.split))


if __name__ == "__main__":
    main()
