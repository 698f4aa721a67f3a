"""nuScenes scenes as raw logs: the keyframe camera JPEGs, the calibration, the ego poses and the CAN
bus `pose` messages, and none of the annotations or maps (needs the devkit, `[nuscenes]` extra).

One log per scene, named after it. Frames are the six cameras' keyframe images (sweeps are left out:
the model reads 2 Hz keyframes), copied byte for byte and named by their own timestamps; keyframes.csv
keeps nuScenes' keyframes (the LIDAR_TOP sample times, which the cameras precede by up to ~45 ms) and
each camera's frame of them, so `data=raw_log` gives the sample `data=nuscenes` gives. Ego poses are
those of every LIDAR_TOP sample_data between the first and the last keyframe (20 Hz with sweeps) and
of every exported camera frame, so each camera's pose at its own time is exact. The planning frame
is LIDAR_TOP's calibration; CAN `pose` messages (vel, accel, rotation_rate, ego frame) within the
scene's span go to can.csv when the CAN bus expansion has them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from uad.data.batch import CAMERA_NAMES
from uad.data.raw_log import writer

LIDAR = "LIDAR_TOP"


def export_nuscenes(root, version: str, out, scenes=None, can_bus_root=None) -> list[Path]:
    """Write one log per scene (all, or the names in `scenes`) under `out`; returns the log folders."""
    from nuscenes.nuscenes import NuScenes

    from uad.data.nuscenes.errors import check_layout

    root = check_layout(root, version)
    nusc = NuScenes(version=version, dataroot=str(root), verbose=False)
    chosen = sorted(nusc.scene, key=lambda s: s["name"])
    if scenes is not None:
        missing = sorted(set(scenes) - {s["name"] for s in chosen})
        if missing:
            raise KeyError(f"nuScenes {root / version}: no scene(s) {missing}")
        chosen = [s for s in chosen if s["name"] in set(scenes)]
    can = _can_api(Path(can_bus_root or root))
    return [_export_scene(nusc, root, scene, Path(out) / scene["name"], can) for scene in chosen]


def _can_api(can_root: Path):
    if not (can_root / "can_bus").is_dir():
        return None
    from nuscenes.can_bus.can_bus_api import NuScenesCanBus

    return NuScenesCanBus(dataroot=str(can_root))


def _export_scene(nusc, root: Path, scene: dict, folder: Path, can) -> Path:
    samples, token = [], scene["first_sample_token"]
    while token:
        samples.append(nusc.get("sample", token))
        token = samples[-1]["next"]
    first = {ch: nusc.get("sample_data", samples[0]["data"][ch]) for ch in (LIDAR, *CAMERA_NAMES)}
    calib = {ch: nusc.get("calibrated_sensor", sd["calibrated_sensor_token"]) for ch, sd in first.items()}
    cameras = [
        writer.camera_record(
            ch,
            (first[ch]["width"], first[ch]["height"]),
            calib[ch]["camera_intrinsic"],
            calib[ch]["translation"],
            calib[ch]["rotation"],
        )
        for ch in CAMERA_NAMES
    ]
    writer.write_calibration(folder, cameras, calib[LIDAR]["translation"], calib[LIDAR]["rotation"])
    poses = {}  # timestamp -> ego_pose record (the first one seen at a timestamp)
    frames = np.zeros((len(samples), len(CAMERA_NAMES)), dtype=np.int64)  # each keyframe's camera frames
    for k, sample in enumerate(samples):
        for n, ch in enumerate(CAMERA_NAMES):
            sd = nusc.get("sample_data", sample["data"][ch])
            if sd["calibrated_sensor_token"] != first[ch]["calibrated_sensor_token"]:
                raise ValueError(f"nuScenes scene {scene['name']}: {ch} changes calibration mid-scene")
            writer.copy_frame(folder, ch, sd["timestamp"], root / sd["filename"])
            poses.setdefault(sd["timestamp"], nusc.get("ego_pose", sd["ego_pose_token"]))
            frames[k, n] = sd["timestamp"]
    writer.write_keyframes(folder, [s["timestamp"] for s in samples], list(CAMERA_NAMES), frames)
    end = samples[-1]["timestamp"]
    sd = first[LIDAR]
    while sd is not None and sd["timestamp"] <= end:
        poses.setdefault(sd["timestamp"], nusc.get("ego_pose", sd["ego_pose_token"]))
        sd = nusc.get("sample_data", sd["next"]) if sd["next"] else None
    stamps = np.array(sorted(poses), dtype=np.int64)
    xyz = np.array([poses[t]["translation"] for t in stamps], dtype=np.float64)
    quat = np.array([poses[t]["rotation"] for t in stamps], dtype=np.float64)
    writer.write_poses(folder, stamps, xyz, quat)
    messages = _messages(can, scene["name"], samples[0]["timestamp"] - 1_000_000, end + 1_000_000)
    if messages:
        writer.write_can(
            folder,
            np.array([m["utime"] for m in messages], dtype=np.int64),
            np.array([m["vel"] for m in messages], dtype=np.float64),
            np.array([m["accel"] for m in messages], dtype=np.float64),
            np.array([m["rotation_rate"] for m in messages], dtype=np.float64),
        )
    return folder


def _messages(can, scene_name: str, start_us: int, end_us: int) -> list[dict]:
    from uad.data.nuscenes.canbus import pose_messages  # needs the devkit, as the rest of this export

    kept = {}
    # one message per timestamp, in time order (the reader wants them increasing)
    for m in pose_messages(can, scene_name):
        if start_us <= m["utime"] <= end_us:
            kept.setdefault(m["utime"], m)
    return [kept[t] for t in sorted(kept)]
