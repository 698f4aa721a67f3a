"""Writes a raw log in the layout that `reader.py` reads (docs/raw_logs.md); used by the exporters.

CSV values are written with `repr` (shortest round-trip form), so a log read back holds exactly the
float64 values that were written.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from uad.data.raw_log.reader import CALIBRATION, CAMERAS, CAN, CAN_COLUMNS, KEYFRAMES, POSE_COLUMNS, POSES


def camera_record(name: str, size_wh, intrinsic, translation, quaternion) -> dict:
    """One calibration.json camera: camera (x right, y down, z forward) -> ego pose, intrinsics."""
    return {
        "name": name,
        "width": int(size_wh[0]),
        "height": int(size_wh[1]),
        "intrinsics": np.asarray(intrinsic, dtype=np.float64).tolist(),
        "translation": [float(v) for v in translation],
        "rotation": [float(v) for v in quaternion],
    }


def write_calibration(folder: Path, cameras: list[dict], plan_translation, plan_quaternion) -> None:
    data = {
        "planning_frame": {
            "translation": [float(v) for v in plan_translation],
            "rotation": [float(v) for v in plan_quaternion],
        },
        "cameras": cameras,
    }
    folder.mkdir(parents=True, exist_ok=True)
    (folder / CALIBRATION).write_text(json.dumps(data, indent=1))


def _write_table(path: Path, columns: tuple[str, ...], stamps_us: np.ndarray, values: np.ndarray) -> None:
    values = np.asarray(values)
    cell = (
        str if np.issubdtype(values.dtype, np.integer) else lambda v: repr(float(v))
    )  # timestamps stay ints
    lines = [",".join(columns)]
    for t, row in zip(np.asarray(stamps_us, dtype=np.int64), values):
        lines.append(",".join([str(int(t)), *(cell(v) for v in row)]))
    path.write_text("\n".join(lines) + "\n")


def write_poses(folder: Path, stamps_us, xyz, quaternion) -> None:
    """ego_poses.csv: ego -> world at each timestamp (x, y, z, qw, qx, qy, qz)."""
    _write_table(folder / POSES, POSE_COLUMNS, stamps_us, np.concatenate([xyz, quaternion], axis=1))


def write_can(folder: Path, stamps_us, velocity, acceleration, angular_velocity) -> None:
    """can.csv: ego-frame velocity, acceleration and angular velocity at each timestamp."""
    values = np.concatenate([velocity, acceleration, angular_velocity], axis=1)
    _write_table(folder / CAN, CAN_COLUMNS, stamps_us, values)


def write_keyframes(folder: Path, stamps_us, cameras: list[str], frames_us) -> None:
    """keyframes.csv: each keyframe's time and, per camera, the timestamp of its frame [K, N]."""
    _write_table(folder / KEYFRAMES, ("timestamp_us", *cameras), stamps_us, frames_us)


def frame_path(folder: Path, camera: str, stamp_us: int, suffix: str) -> Path:
    path = folder / CAMERAS / camera / f"{int(stamp_us)}{suffix}"
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def copy_frame(folder: Path, camera: str, stamp_us: int, source: Path) -> None:
    shutil.copyfile(source, frame_path(folder, camera, stamp_us, Path(source).suffix.lower()))
