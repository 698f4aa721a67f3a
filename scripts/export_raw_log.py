"""Write raw logs (docs/raw_logs.md: frames, calibration, ego poses, CAN; no labels) from the town or nuScenes.

    python scripts/export_raw_log.py town --out /data/raw_logs/town --split val --scenes 0 1 [--rig stp3]
    python scripts/export_raw_log.py nuscenes --root /data/nuscenes --version v1.0-mini --out /data/raw_logs/nus

Then train on them without any label: `python train.py data=raw_log data.dataset.root=<out> ...`.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path


def main(argv: list[str] | None = None) -> list[Path]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sources = parser.add_subparsers(dest="source", required=True)
    town = sources.add_parser("town", help="scenes of the synthetic town")
    town.add_argument("--split", default="val", help="train | val | test (its seed picks the town)")
    town.add_argument("--scenes", type=int, nargs="+", default=[0], help="scene indices of the split")
    town.add_argument("--keyframes", type=int, default=None, help="frames of the first N keyframes only")
    town.add_argument("--image-size", type=int, nargs=2, default=[128, 224], metavar=("H", "W"))
    town.add_argument("--rig", default="nuscenes", help="conf/rig/ name or a rig YAML path")
    nus = sources.add_parser("nuscenes", help="scenes of a nuScenes install (devkit layout)")
    nus.add_argument("--root", required=True, help="nuScenes folder holding <version>/, samples/")
    nus.add_argument("--version", default="v1.0-trainval")
    nus.add_argument("--scenes", nargs="+", default=None, help="scene names (default: all)")
    nus.add_argument("--can-bus-root", default=None, help="parent of can_bus/ when not under --root")
    for sub in (town, nus):
        sub.add_argument("--out", required=True, help="folder that receives one log folder per scene")
    args = parser.parse_args(argv)

    start = time.perf_counter()
    if args.source == "town":
        from uad.data.raw_log.export_town import export_town

        folders = export_town(
            args.out, args.split, args.scenes, args.keyframes, tuple(args.image_size), args.rig
        )
    else:
        from uad.data.raw_log.export_nuscenes import export_nuscenes

        folders = export_nuscenes(args.root, args.version, args.out, args.scenes, args.can_bus_root)
    for folder in folders:
        frames = sum(1 for _ in (folder / "cameras").rglob("*.*"))
        print(f"wrote {folder} ({frames} frames)")
    print(f"{len(folders)} log(s) in {time.perf_counter() - start:.1f} s")
    return folders


if __name__ == "__main__":
    main()
