"""The compact per-keyframe index: everything of DESIGN.md §3 except the image pixels.

Built once from the devkit tables (`scripts/prepare_nuscenes.py`, or `build_index=true`), so that
training start-up and `__getitem__` never walk the devkit tables. One record per keyframe, stored as
flat numpy arrays (cheap to share with forked DataLoader workers, no per-record Python objects):

- keyframes [K]: token, scene id, frame, timestamp, lidar2global [4, 4], per camera (order
  `batch.CAMERA_NAMES`) the image file, original size, intrinsics and cam_from_lidar [4, 4] (through
  each sensor's own ego pose), ego_status [6] and whether it came from the CAN bus;
- boxes (rows `box_start[k]:box_start[k+1]` of keyframe k): detection-class annotations in the
  global frame (centre, size w/l/h, quaternion w/x/y/z), fine class index into `uad.classes.CLASSES`,
  instance id, visible fraction (midpoint of the nuScenes visibility bin);
- scenes [S]: name, map location, keyframe range; map rings of road_segment/lane polygons.
Future trajectories, queues and occupancy are cheap functions of these arrays (dataset.py).
"""

from __future__ import annotations

import json
import time
import warnings
from pathlib import Path

import numpy as np
from nuscenes.eval.detection.utils import category_to_detection_name
from nuscenes.utils.geometry_utils import transform_matrix
from pyquaternion import Quaternion
from tqdm import tqdm

from uad.classes import CLASSES
from uad.data.batch import CAMERA_NAMES
from uad.data.nuscenes.canbus import EgoStatusReader
from uad.data.nuscenes.errors import (
    NuScenesDataError,
    check_layout,
    check_map_expansion,
    check_map_masks,
    map_expansion_path,
)
from uad.data.nuscenes.map_boundary import extract_road_rings
from uad.data.poses import rigid_inverse

LIDAR = "LIDAR_TOP"


def build_index(
    root: str | Path,
    version: str,
    can_bus_root: str | Path | None = None,
    require_can_bus: bool = True,
    require_map: bool = True,
    progress: bool = True,
) -> dict[str, np.ndarray]:
    """Walk the devkit tables once and return the index arrays (plus `meta_json`)."""
    from nuscenes.nuscenes import NuScenes

    start = time.perf_counter()
    root = check_layout(root, version)
    check_map_masks(root, json.loads((root / version / "map.json").read_text()))
    nusc = NuScenes(version=version, dataroot=str(root), verbose=False)
    load_s = time.perf_counter() - start
    visible = {v["token"]: _visibility_fraction(v["level"]) for v in nusc.visibility}
    scenes = sorted(nusc.scene, key=lambda s: s["name"])
    scene_location = [nusc.get("log", s["log_token"])["location"] for s in scenes]
    locations = sorted(set(scene_location))
    if require_map:
        check_map_expansion(root, locations)
    map_locations = [loc for loc in locations if map_expansion_path(root, loc).is_file()]
    if len(map_locations) < len(locations):
        warnings.warn(
            f"nuScenes: no map expansion for {sorted(set(locations) - set(map_locations))} "
            "(require_map=false): drivable_boundary is empty there",
            stacklevel=2,
        )
    reader = EgoStatusReader(can_bus_root or root, require=require_can_bus)

    walk_start = time.perf_counter()
    frames, boxes, status, from_can, scene_start = [], [], [], [], [0]
    for scene_id, scene in enumerate(tqdm(scenes, desc="nuScenes index", disable=not progress)):
        records = [
            _keyframe(nusc, token, scene_id, frame) for frame, token in enumerate(_samples(nusc, scene))
        ]
        scene_status, scene_can = reader.scene(
            scene["name"],
            np.array([r["timestamp_us"] for r in records], dtype=np.float64),
            np.stack([r["lidar2ego"] for r in records]),
            np.stack([r["ego2global"] for r in records]),
            np.stack([r["lidar2global"] for r in records]),
        )
        for record in records:
            boxes.append(_boxes(nusc, record.pop("anns"), visible))
        frames += records
        status.append(scene_status)
        from_can.append(scene_can)
        scene_start.append(scene_start[-1] + len(records))
    walk_s = time.perf_counter() - walk_start
    from_can = np.concatenate(from_can)
    no_can = sorted({scenes[f["scene"]]["name"] for f, c in zip(frames, from_can) if not c})
    if no_can and reader.dir_found:
        warnings.warn(
            f"nuScenes: {len(no_can)} scene(s) without CAN bus pose messages use ego-pose finite "
            f"differences for ego_status: {', '.join(no_can[:20])}{' ...' if len(no_can) > 20 else ''}",
            stacklevel=2,
        )
    box_counts = [len(b["label"]) for b in boxes]
    index = {
        "token": np.array([f["token"] for f in frames], dtype=np.bytes_),  # ASCII: 1 byte per char
        "scene": np.array([f["scene"] for f in frames], dtype=np.int64),
        "frame": np.array([f["frame"] for f in frames], dtype=np.int64),
        "timestamp": np.array([f["timestamp_us"] * 1e-6 for f in frames], dtype=np.float64),
        "lidar2global": np.stack([f["lidar2global"] for f in frames]),
        "cam_file": np.array([f["cam_file"] for f in frames], dtype=np.bytes_),
        "cam_size": np.array([f["cam_size"] for f in frames], dtype=np.int64),
        "cam_intrinsic": np.stack([f["cam_intrinsic"] for f in frames]),
        "cam_from_lidar": np.stack([f["cam_from_lidar"] for f in frames]),
        "ego_status": np.concatenate(status).astype(np.float32),
        "ego_status_can_bus": from_can,
        "box_start": np.concatenate([[0], np.cumsum(box_counts)]).astype(np.int64),
        "scene_name": np.array([s["name"] for s in scenes], dtype=str),
        "scene_location": np.array(scene_location, dtype=str),
        "scene_start": np.array(scene_start, dtype=np.int64),
    }
    for key in ("center", "size", "rotation", "label", "instance", "visible"):
        index[f"box_{key}"] = np.concatenate([b[key] for b in boxes])
    map_start = time.perf_counter()
    index.update(extract_road_rings(root, map_locations))
    meta = {
        "version": version,
        "root": str(root.resolve()),
        "can_bus_dir_found": reader.dir_found,
        "map_locations": map_locations,
        "keyframes": len(frames),
        "boxes": int(sum(box_counts)),
        "table_load_s": round(load_s, 3),
        "keyframe_walk_s": round(walk_s, 3),
        "map_s": round(time.perf_counter() - map_start, 3),
        "build_s": round(time.perf_counter() - start, 3),
    }
    index["meta_json"] = np.array(json.dumps(meta))
    return index


def _samples(nusc, scene: dict) -> list[str]:
    tokens, token = [], scene["first_sample_token"]
    while token:
        tokens.append(token)
        token = nusc.get("sample", token)["next"]
    return tokens


def _pose(record: dict) -> np.ndarray:
    return transform_matrix(record["translation"], Quaternion(record["rotation"]))


def _keyframe(nusc, token: str, scene_id: int, frame: int) -> dict:
    sample = nusc.get("sample", token)
    if LIDAR not in sample["data"]:
        raise NuScenesDataError(f"nuScenes: sample {token}: no {LIDAR} sample_data (key 'data.{LIDAR}')")
    lidar = nusc.get("sample_data", sample["data"][LIDAR])
    lidar2ego = _pose(nusc.get("calibrated_sensor", lidar["calibrated_sensor_token"]))
    ego2global = _pose(nusc.get("ego_pose", lidar["ego_pose_token"]))
    lidar2global = ego2global @ lidar2ego
    record = {
        "token": token,
        "scene": scene_id,
        "frame": frame,
        "timestamp_us": float(sample["timestamp"]),
        "lidar2ego": lidar2ego,
        "ego2global": ego2global,
        "lidar2global": lidar2global,
        "cam_file": [],
        "cam_size": [],
        "cam_intrinsic": [],
        "cam_from_lidar": [],
        "anns": sample["anns"],
    }
    missing = [c for c in CAMERA_NAMES if c not in sample["data"]]
    if missing:
        cams = sorted(k for k in sample["data"] if k.startswith("CAM"))
        raise NuScenesDataError(
            f"nuScenes: sample {token}: expected the {len(CAMERA_NAMES)} cameras {list(CAMERA_NAMES)}, "
            f"got {len(cams)} {cams}; missing key(s) {missing}"
        )
    for cam in CAMERA_NAMES:
        data = nusc.get("sample_data", sample["data"][cam])
        calib = nusc.get("calibrated_sensor", data["calibrated_sensor_token"])
        _check_calibration(token, cam, calib)
        intrinsic = np.asarray(calib["camera_intrinsic"], dtype=np.float64)
        cam2global = _pose(nusc.get("ego_pose", data["ego_pose_token"])) @ _pose(calib)
        cam_from_lidar = rigid_inverse(cam2global) @ lidar2global
        if not np.isfinite(cam_from_lidar).all():
            raise NuScenesDataError(
                f"nuScenes: sample {token} camera {cam}: non-finite ego_pose {data['ego_pose_token']} "
                f"or {LIDAR} pose (key 'cam_from_lidar')"
            )
        record["cam_file"].append(data["filename"])
        record["cam_size"].append((data["width"], data["height"]))
        record["cam_intrinsic"].append(intrinsic)
        record["cam_from_lidar"].append(cam_from_lidar)
    return record


def _check_calibration(token: str, cam: str, calib: dict) -> None:
    """A camera calibration must be a finite 3x3 intrinsic, translation [3] and unit-able quaternion [4]."""
    for key, shape in (("camera_intrinsic", (3, 3)), ("translation", (3,)), ("rotation", (4,))):
        value = np.asarray(calib[key], dtype=np.float64)
        if value.shape != shape or not np.isfinite(value).all() or (key == "rotation" and not value.any()):
            raise NuScenesDataError(
                f"nuScenes: sample {token} camera {cam}: calibrated_sensor {calib['token']} key {key!r} "
                f"must be a finite array of shape {shape}, got {calib[key]}"
            )


def _boxes(nusc, ann_tokens: list[str], visible: dict[str, float]) -> dict[str, np.ndarray]:
    rows = []
    for token in ann_tokens:
        ann = nusc.get("sample_annotation", token)
        name = category_to_detection_name(ann["category_name"])
        if name is None:
            continue
        rows.append(
            (
                ann["translation"],
                ann["size"],
                ann["rotation"],
                CLASSES.index(name),
                nusc.getind("instance", ann["instance_token"]),
                visible.get(ann["visibility_token"], 1.0),
            )
        )
    center, size, rotation, label, instance, vis = zip(*rows) if rows else ([], [], [], [], [], [])
    return {
        "center": np.asarray(center, dtype=np.float64).reshape(-1, 3),
        "size": np.asarray(size, dtype=np.float32).reshape(-1, 3),
        "rotation": np.asarray(rotation, dtype=np.float64).reshape(-1, 4),
        "label": np.asarray(label, dtype=np.int64),
        "instance": np.asarray(instance, dtype=np.int64),
        "visible": np.asarray(vis, dtype=np.float32),
    }


def _visibility_fraction(level: str) -> float:
    """nuScenes visibility bin ('v0-40', 'v40-60', 'v60-80', 'v80-100') -> its midpoint fraction."""
    try:
        low, high = (float(x) for x in level.lstrip("v").split("-"))
    except ValueError:
        raise NuScenesDataError(
            f"nuScenes: visibility level {level!r} is not of the form 'vLOW-HIGH'"
        ) from None
    return 0.5 * (low + high) / 100.0
