"""Statistics of a synthetic-town split, from the simulation (no rendering needed):

    python scripts/data_stats.py [--split val] [--scenes N] [--seed S]

command shares (UniAD rule on the 3 s GT trajectory), GT objects per sample per class (within the
dataset's box range), mean expert speed, and the share of samples where the expert brakes for an
obstacle (or stands behind one), with the breakdown of what limits its speed. Two rows for closed
loop (docs/closed_loop.md): the share of samples whose expert future departs by more than 2 m (and
4 m) from the constant-turn-rate-and-acceleration extrapolation of its current speed, acceleration and
yaw rate (`uad.closed_loop.situations`: what a planner reading only ego state cannot foresee), and how
often the closed-loop route command (next manoeuvre within 10 m) agrees with the UniAD command.

`--recovery N` (train split) adds N recovery drives (`data.dataset.recovery`, recorded once into
`--driven-dir`) and `--driven <round files>` aggregation rounds, and prints how far the samples of each
source lie from the lane centre, their heading error and how many stand still with a plan that sets off.
`--crossers N` adds N pedestrians crossing the ego's route to every train scene and recovery drive
(`data.dataset.crossers`, `data.dataset.recovery.crossers`).

`--command-grid` adds how often the route command agrees with the UniAD command for each look-ahead d
and end margin e of `uad.closed_loop.command` (and for look-aheads proportional to the expert's
speed): the sweep docs/closed_loop.md quotes (`--split train --command-grid`), with the agreement per
command at the default look-ahead.

`--object-pixels` adds how large the pedestrians and vehicles ahead appear in the front camera, per
distance band: the height and width of their image rectangles in pixels at `--image-size` (the rig of
`--rig`), from the boxes alone (`uad.data.synthetic.projection`, as the GT 2D boxes).
"""

from __future__ import annotations

import argparse
from collections import Counter

import numpy as np

from uad.classes import CLASSES
from uad.closed_loop.command import LOOKAHEAD, command_agreement, scene_future_commands, scene_route_commands
from uad.closed_loop.situations import DEPARTURE, departure
from uad.data.synthetic import SyntheticTownDataset
from uad.data.synthetic.driven import lane_offsets
from uad.data.synthetic.projection import box_corners, image_rects
from uad.geometry import COMMAND_NAMES

GRID_LOOKAHEADS = (0.0, 10.0, 20.0, 30.0)  # m
GRID_END_MARGINS = (0.0, 2.0, 4.0, 6.0, 8.0, 10.0)  # m
GRID_LOOKAHEAD_TIMES = (1.0, 1.5, 2.0)  # s x the expert's speed, at end margin 0
PIXEL_BANDS = (0.0, 10.0, 20.0, 30.0, 40.0, 60.0)  # m from the ego to a box centre
# narrower than uad.classes.CLASS_TO_GROUP's "vehicle" on purpose: the cars, trucks, buses and trailers
# a plan brakes behind, not the town's construction vehicles and motorcycles
PIXEL_GROUPS = {"pedestrian": ("pedestrian",), "vehicle": ("car", "truck", "bus", "trailer")}


def split_statistics(dataset: SyntheticTownDataset) -> dict:
    commands, classes, reasons = Counter(), Counter(), Counter()
    speeds, braking, status, future, mask, reasons_list = [], [], [], [], [], []
    for index in range(len(dataset)):
        ann = dataset.annotations(index)
        status.append(ann["ego_status"].numpy())
        future.append(ann["gt_traj"].numpy())
        mask.append(ann["gt_traj_mask"].numpy())
        commands[COMMAND_NAMES[int(ann["command"])]] += 1
        classes.update(CLASSES[int(c)] for c in ann["gt_boxes_3d"]["label"])
        reasons[ann["meta"]["reason"]] += 1
        reasons_list.append(ann["meta"]["reason"])
        speeds.append(ann["meta"]["speed"])
        braking.append(ann["meta"]["braking"])
    n = len(dataset)
    gap = departure(np.stack(status), np.stack(future), np.stack(mask))
    scenes = [dataset.scene(i) for i in range(dataset.num_scenes)]
    route = np.concatenate([scene_route_commands(sc) for sc in scenes])
    uniad = np.concatenate([scene_future_commands(sc) for sc in scenes])
    return {
        "samples": n,
        "commands": {c: commands[c] / n for c in COMMAND_NAMES},
        "objects_per_sample": {c: classes[c] / n for c in CLASSES},
        "mean_speed": float(np.mean(speeds)),
        "speed_std": float(np.std(speeds)),
        "stopped": float(np.mean(np.asarray(speeds) < 0.5)),
        "braking_for_obstacle": float(np.mean(braking)),
        "limited_by": {r: reasons[r] / n for r in sorted(reasons)},
        "departs": float(np.mean(gap > DEPARTURE)),
        "departs_4m": float(np.mean(gap > 4.0)),
        "departs_by_reason": {
            r: float(np.mean(gap[np.array(reasons_list) == r] > DEPARTURE)) for r in sorted(reasons)
        },
        "route_command_agreement": float(np.mean(route == uniad)),
        "route_command_agreement_by_command": {
            c: float(np.mean(route[uniad == k] == k)) if (uniad == k).any() else float("nan")
            for k, c in enumerate(COMMAND_NAMES)
        },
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
    lines.append(
        f"| expert's next 3 s depart > {DEPARTURE:g} m (> 4 m) from its ego-state extrapolation | "
        f"{100 * stats['departs']:.1f} % ({100 * stats['departs_4m']:.1f} %) |"
    )
    for r, share in stats["departs_by_reason"].items():
        lines.append(f"| ... of the samples limited by {r} | {100 * share:.1f} % |")
    per = ", ".join(f"{c} {100 * v:.1f} %" for c, v in stats["route_command_agreement_by_command"].items())
    lines.append(
        f"| route command = UniAD command | {100 * stats['route_command_agreement']:.1f} % ({per}) |"
    )
    return "\n".join(lines)


def command_grid(dataset: SyntheticTownDataset) -> dict:
    """Route-command agreement with the UniAD command over the split's keyframes: {"grid": {(d, e):
    ...}, "per_speed": {(t, 0): ...}} as `command_agreement` gives them."""
    scenes = [dataset.scene(i) for i in range(dataset.num_scenes)]
    return {
        "grid": command_agreement(scenes, GRID_LOOKAHEADS, GRID_END_MARGINS),
        "per_speed": command_agreement(scenes, GRID_LOOKAHEAD_TIMES, (0.0,), per_speed=True),
    }


def command_grid_markdown(grid: dict, split: str, samples: int) -> str:
    """The d x e grid of overall agreement, then per command (and their mean, which weighs the rare
    turns as much as STRAIGHT) at the default look-ahead and at the speed-proportional ones."""
    lines = [
        f"## route command = UniAD command, look-ahead d x end margin e (split `{split}`, {samples} samples)",
        "",
        "| d \\ e | " + " | ".join(f"{e:g} m" for e in GRID_END_MARGINS) + " |",
        "|---|" + "---:|" * len(GRID_END_MARGINS),
    ]
    for d in GRID_LOOKAHEADS:
        cells = " | ".join(f"{100 * grid['grid'][(d, e)][0]:.1f} %" for e in GRID_END_MARGINS)
        lines.append(f"| {d:g} m | {cells} |")
    lines += [
        "",
        "| look-ahead | end margin | agreement | " + " | ".join(COMMAND_NAMES) + " | mean of the three |",
        "|---|---:|---:|" + "---:|" * (len(COMMAND_NAMES) + 1),
    ]
    rows = [(f"{LOOKAHEAD:g} m", e, grid["grid"][(LOOKAHEAD, e)]) for e in GRID_END_MARGINS]
    rows += [(f"{t:g} s x speed", 0.0, grid["per_speed"][(t, 0.0)]) for t in GRID_LOOKAHEAD_TIMES]
    for name, e, (agree, per) in rows:
        cells = " | ".join(f"{100 * per[k]:.1f} %" for k in range(len(COMMAND_NAMES)))
        lines.append(
            f"| {name} | {e:g} m | {100 * agree:.1f} % | {cells} | {100 * np.nanmean(list(per.values())):.1f} % |"
        )
    return "\n".join(lines)


def object_pixels(dataset: SyntheticTownDataset, camera: str = "CAM_FRONT") -> dict:
    """{(group, band index): (heights [px], widths [px])} of the boxes `camera` sees, over the split."""
    cam = list(dataset.rig.names).index(camera)
    lidar2cam, intrinsics = dataset.rig.lidar2cam()[cam : cam + 1], dataset.rig.intrinsics()[cam : cam + 1]
    group_of = {CLASSES.index(c): g for g, classes in PIXEL_GROUPS.items() for c in classes}
    sizes = {}
    for index in range(len(dataset)):
        boxes3d = dataset.annotations(index)["gt_boxes_3d"]
        boxes, labels = boxes3d["boxes"].numpy(), boxes3d["label"].numpy()
        if not len(boxes):
            continue
        rects, seen = image_rects(box_corners(boxes), lidar2cam, intrinsics, dataset.image_size)
        distance = np.linalg.norm(boxes[:, :2], axis=1)
        band = np.searchsorted(PIXEL_BANDS, distance, side="right") - 1
        for m in np.flatnonzero(seen[0]):
            group = group_of.get(int(labels[m]))
            if group is None or not 0 <= band[m] < len(PIXEL_BANDS) - 1:
                continue
            x0, y0, x1, y1 = rects[0, m]
            heights, widths = sizes.setdefault((group, int(band[m])), ([], []))
            heights.append(y1 - y0)
            widths.append(x1 - x0)
    return sizes


def object_pixels_markdown(sizes: dict, split: str, image_size, camera: str = "CAM_FRONT") -> str:
    h, w = image_size
    lines = [
        f"## objects in {camera} at {h} x {w} px (split `{split}`): image rectangle, median [10th-90th percentile]",
        "",
        "| object | distance | boxes | height (px) | width (px) | narrower than 2 px |",
        "|---|---|---:|---|---|---:|",
    ]
    for group in PIXEL_GROUPS:
        for b in range(len(PIXEL_BANDS) - 1):
            if (group, b) not in sizes:
                continue
            heights, widths = (np.array(v) for v in sizes[(group, b)])
            cells = [
                f"{np.median(v):.1f} [{np.percentile(v, 10):.1f}-{np.percentile(v, 90):.1f}]"
                for v in (heights, widths)
            ]
            lines.append(
                f"| {group} | {PIXEL_BANDS[b]:g}-{PIXEL_BANDS[b + 1]:g} m | {len(heights)} | {cells[0]} | {cells[1]} "
                f"| {100 * np.mean(widths < 2.0):.0f} % |"
            )
    return "\n".join(lines)


def offset_statistics(dataset: SyntheticTownDataset) -> dict:
    """Per source (clean, recovery, aggregation): samples, |lateral offset| from the lane centre and
    |heading error| (mean, 90th percentile, max), standing still (< 0.5 m/s) and standing with a
    plan that moves more than 1 m in 3 s (the expert setting off)."""
    rows = {}

    def add(source, lateral, heading, speed, reach):
        row = rows.setdefault(source, {"lateral": [], "heading": [], "speed": [], "reach": []})
        for key, values in zip(("lateral", "heading", "speed", "reach"), (lateral, heading, speed, reach)):
            row[key].extend(np.abs(np.asarray(values, dtype=np.float64)).tolist())

    for index in range(dataset.num_scenes):
        scene = dataset.scene(index)
        frames = np.arange(scene.num_keyframes)
        reach = [
            np.linalg.norm(
                scene.ego_xy[scene.keyframe_steps[min(k + 6, len(frames) - 1)]]
                - scene.ego_xy[scene.keyframe_steps[k]]
            )
            for k in frames
        ]
        add("clean", *lane_offsets(scene, frames), scene.ego_status["speed"][scene.keyframe_steps], reach)
    for r, data in enumerate(dataset.rounds):
        for e in range(len(data["episodes"])):
            scene = dataset.scene(("driven", r, e))
            frames = scene.sample_keyframes
            reach = np.linalg.norm(scene.plans[frames, -1], axis=1)
            add(data["kind"], *lane_offsets(scene, frames), scene.statuses[frames, -1], reach)
    out = {}
    for source, row in rows.items():
        lateral, heading = np.array(row["lateral"]), np.degrees(np.array(row["heading"]))
        standing = np.array(row["speed"]) < 0.5
        out[source] = {
            "samples": len(lateral),
            "lateral": (lateral.mean(), np.percentile(lateral, 90), lateral.max()),
            "heading": (heading.mean(), np.percentile(heading, 90), heading.max()),
            "standing": float(standing.mean()),
            "sets_off": float((standing & (np.array(row["reach"]) > 1.0)).mean()),
        }
    return out


def offsets_markdown(stats: dict) -> str:
    lines = [
        "| source | samples | off the lane centre, mean / p90 / max (m) | heading error, mean / p90 / max (deg) "
        "| standing (< 0.5 m/s) | standing, plan sets off (> 1 m in 3 s) |",
        "|---|---:|---|---|---:|---:|",
    ]
    for source, s in stats.items():
        lat, head = s["lateral"], s["heading"]
        lines.append(
            f"| {source} | {s['samples']} | {lat[0]:.2f} / {lat[1]:.2f} / {lat[2]:.2f} | {head[0]:.1f} / "
            f"{head[1]:.1f} / {head[2]:.1f} | {100 * s['standing']:.1f} % | {100 * s['sets_off']:.1f} % |"
        )
    return "\n".join(lines)


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--split", default="val")
    parser.add_argument(
        "--scenes", type=int, default=None, help="scenes of the split (default: the config's 8/48)"
    )
    parser.add_argument("--seed", type=int, default=None, help="override the split's seed")
    parser.add_argument("--recovery", type=int, default=0, help="recovery drives added to the train split")
    parser.add_argument("--driven-dir", default="logs/driven", help="where recovery rounds are kept")
    parser.add_argument("--driven", nargs="*", default=[], help="drive round files added to the train split")
    parser.add_argument("--crossers", type=int, default=0, help="extra route crossers per train scene")
    parser.add_argument(
        "--command-grid", action="store_true", help="route-command agreement per look-ahead and end margin"
    )
    parser.add_argument(
        "--object-pixels", action="store_true", help="size in pixels of the objects ahead, per distance"
    )
    parser.add_argument("--rig", default="nuscenes", help="camera rig (conf/rig/<name>.yaml or a path)")
    parser.add_argument("--image-size", type=int, nargs=2, default=None, metavar=("H", "W"))
    args = parser.parse_args(argv)
    kwargs = {"rig": args.rig}
    if args.image_size:
        kwargs["image_size"] = tuple(args.image_size)
    if args.scenes is not None:
        kwargs["num_scenes"] = {args.split: args.scenes}
    if args.seed is not None:
        kwargs["seeds"] = {args.split: args.seed}
    if kwargs and "num_scenes" in kwargs and "seeds" not in kwargs:
        kwargs["seeds"] = {args.split: {"train": 1001, "val": 2002, "test": 3003}.get(args.split, 0)}
    if "seeds" in kwargs and "num_scenes" not in kwargs:
        kwargs["num_scenes"] = {args.split: {"train": 48}.get(args.split, 8)}
    if args.recovery:
        kwargs["recovery"] = {"episodes": args.recovery, "dir": args.driven_dir, "crossers": args.crossers}
    if args.driven:
        kwargs["driven"] = args.driven
    if args.crossers:
        kwargs["crossers"] = args.crossers
    dataset = SyntheticTownDataset(split=args.split, **kwargs)
    if dataset.rounds:  # the split statistics below read the clean samples only
        print(offsets_markdown(offset_statistics(dataset)) + "\n")
        dataset.driven_index = []
    print(to_markdown(split_statistics(dataset), args.split))
    if args.command_grid:
        print("\n" + command_grid_markdown(command_grid(dataset), args.split, len(dataset)))
    if args.object_pixels:
        sizes = object_pixels(dataset)
        print("\n" + object_pixels_markdown(sizes, args.split, dataset.image_size))


if __name__ == "__main__":
    main()
