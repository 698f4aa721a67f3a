"""Build the compact nuScenes index once, so training start-up never walks the devkit tables.

    python scripts/prepare_nuscenes.py --root /data/nuscenes --version v1.0-trainval
    python scripts/prepare_nuscenes.py --root /data/nuscenes --version v1.0-mini --out /tmp/mini.npz

Writes <root>/uad_index_<version>.npz by default (`--out` for a read-only dataset; then pass the same
path as data.dataset.index_path=...). The write is atomic; the timings are printed at the end.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from uad.data.nuscenes import build_index, default_index_path, save_index


def main(argv: list[str] | None = None) -> Path:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", required=True, help="nuScenes folder holding <version>/, samples/, maps/")
    parser.add_argument("--version", default="v1.0-trainval", help="v1.0-trainval, v1.0-mini, v1.0-test")
    parser.add_argument("--out", default=None, help="index file (default <root>/uad_index_<version>.npz)")
    parser.add_argument("--can-bus-root", default=None, help="parent of can_bus/ when not under --root")
    parser.add_argument(
        "--no-require-can-bus",
        action="store_true",
        help="without can_bus/, derive ego_status from ego-pose finite differences instead of failing",
    )
    parser.add_argument(
        "--no-require-map",
        action="store_true",
        help="without maps/expansion/, leave drivable_boundary empty instead of failing",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)

    start = time.perf_counter()
    root = Path(args.root).expanduser()
    out = Path(args.out).expanduser() if args.out else default_index_path(root, args.version)
    index = build_index(
        root,
        args.version,
        can_bus_root=args.can_bus_root,
        require_can_bus=not args.no_require_can_bus,
        require_map=not args.no_require_map,
        progress=not args.quiet,
    )
    save_index(index, out, root, args.version)
    meta = json.loads(str(index["meta_json"]))
    total = time.perf_counter() - start
    per_frame = meta["keyframe_walk_s"] / max(meta["keyframes"], 1)
    print(
        f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB): {meta['keyframes']} keyframes, {meta['boxes']} boxes, "
        f"{len(index['scene_name'])} scenes, maps {meta['map_locations']}, CAN bus {meta['can_bus_dir_found']}"
    )
    print(
        f"time: {total:.2f} s total = {meta['table_load_s']:.2f} s devkit table load + "
        f"{meta['keyframe_walk_s']:.2f} s keyframes ({1e3 * per_frame:.2f} ms each, CAN bus included) + "
        f"{meta['map_s']:.2f} s map expansion + writing"
    )
    return out


if __name__ == "__main__":
    main()
