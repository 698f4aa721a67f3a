"""Reads one raw-log folder (docs/raw_logs.md) into arrays, checking every file it reads.

    <log>/calibration.json           cameras (name, width, height, intrinsics, camera -> ego pose) and
                                     the planning frame's pose in the ego frame
    <log>/ego_poses.csv              timestamp_us, x, y, z, qw, qx, qy, qz: ego -> world, any rate
    <log>/can.csv        (optional)  timestamp_us, vx, vy, vz, ax, ay, az, wx, wy, wz in the ego frame
    <log>/keyframes.csv  (optional)  timestamp_us, then one column per camera: the keyframes the log
                                     was recorded with and each camera's frame of them (nuScenes)
    <log>/cameras/<NAME>/<timestamp_us>.jpg|.png

Nothing is interpolated or matched here (that is `keyframes.py`); this module only turns files into
validated arrays, and every error names the file and the field, row or camera at fault.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from uad.data.poses import pose_matrices
from uad.data.raw_log.errors import RawLogError, RawLogMissingError

CALIBRATION, POSES, CAN, CAMERAS = "calibration.json", "ego_poses.csv", "can.csv", "cameras"
KEYFRAMES = "keyframes.csv"
POSE_COLUMNS = ("timestamp_us", "x", "y", "z", "qw", "qx", "qy", "qz")
CAN_COLUMNS = ("timestamp_us", "vx", "vy", "vz", "ax", "ay", "az", "wx", "wy", "wz")
CAMERA_FIELDS = ("name", "width", "height", "intrinsics", "translation", "rotation")
FRAME_SUFFIXES = (".jpg", ".jpeg", ".png")


@dataclass
class CameraCalibration:
    name: str
    size: tuple[int, int]  # (W, H) of the recorded files
    intrinsic: np.ndarray  # [3, 3]
    cam2ego: np.ndarray  # [4, 4], camera axes x right, y down, z forward (OpenCV)


@dataclass
class RawLog:
    name: str
    folder: Path
    cameras: list[CameraCalibration]
    plan2ego: np.ndarray  # [4, 4] planning frame (x right, y forward, z up) -> ego
    pose_us: np.ndarray  # [P] int64, strictly increasing
    pose_xyz: np.ndarray  # [P, 3]
    pose_quat: np.ndarray  # [P, 4] (w, x, y, z)
    can_us: np.ndarray | None  # [C] int64 or None without can.csv
    can: np.ndarray | None  # [C, 9]: velocity, acceleration, angular velocity (ego frame)
    frame_us: dict[str, np.ndarray]  # camera -> [F] int64, strictly increasing
    frame_files: dict[str, list[Path]]  # camera -> [F] files
    keyframe_us: np.ndarray | None = None  # [K] int64 from keyframes.csv, None without it
    keyframe_frames_us: np.ndarray | None = None  # [K, N] int64: each camera's frame of each keyframe


def read_log(folder: str | Path) -> RawLog:
    folder = Path(folder).expanduser()
    if not folder.is_dir():
        raise RawLogMissingError(f"raw log: folder {folder} not found (set data.dataset.root)")
    cameras, plan2ego = read_calibration(folder / CALIBRATION)
    pose_us, poses = read_table(folder / POSES, POSE_COLUMNS)
    if len(pose_us) < 2:
        raise RawLogError(f"raw log {folder / POSES}: needs at least 2 ego poses, got {len(pose_us)}")
    quat = poses[:, 3:7]
    if (np.linalg.norm(quat, axis=1) < 1e-6).any():
        row = int(np.flatnonzero(np.linalg.norm(quat, axis=1) < 1e-6)[0])
        raise RawLogError(f"raw log {folder / POSES}: row {row + 2}: quaternion (qw, qx, qy, qz) is zero")
    can_us, can = read_table(folder / CAN, CAN_COLUMNS) if (folder / CAN).is_file() else (None, None)
    frame_us, frame_files = read_frames(folder, [c.name for c in cameras])
    keyframe_us = keyframe_frames_us = None
    if (folder / KEYFRAMES).is_file():
        names = tuple(c.name for c in cameras)
        keyframe_us, frames = read_table(folder / KEYFRAMES, ("timestamp_us", *names))
        keyframe_frames_us = frames.astype(np.int64)  # exact: microseconds stay below 2**53
    return RawLog(
        folder.name,
        folder,
        cameras,
        plan2ego,
        pose_us,
        poses[:, :3],
        quat,
        can_us,
        can,
        frame_us,
        frame_files,
        keyframe_us,
        keyframe_frames_us,
    )


def read_calibration(path: Path) -> tuple[list[CameraCalibration], np.ndarray]:
    if not path.is_file():
        raise RawLogMissingError(f"raw log: calibration file {path} not found (docs/raw_logs.md)")
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise RawLogError(f"raw log {path}: not valid JSON ({err})") from err
    for key in ("planning_frame", "cameras"):
        if key not in data:
            raise RawLogError(f"raw log {path}: missing field {key!r}")
    plan2ego = _pose(data["planning_frame"], path, "planning_frame")
    if not isinstance(data["cameras"], list) or not data["cameras"]:
        raise RawLogError(f"raw log {path}: field 'cameras' must be a non-empty list")
    cameras = []
    for i, cam in enumerate(data["cameras"]):
        missing = [f for f in CAMERA_FIELDS if f not in cam]
        if missing:
            raise RawLogError(
                f"raw log {path}: cameras[{i}] ({cam.get('name', '?')}): missing field(s) {missing}"
            )
        where = f"cameras[{i}] ({cam['name']})"
        intrinsic = _array(cam["intrinsics"], (3, 3), path, f"{where}.intrinsics")
        size = (int(cam["width"]), int(cam["height"]))
        if min(size) <= 0:
            raise RawLogError(f"raw log {path}: {where}: width and height must be > 0, got {size}")
        cameras.append(CameraCalibration(str(cam["name"]), size, intrinsic, _pose(cam, path, where)))
    names = [c.name for c in cameras]
    if len(set(names)) != len(names):
        raise RawLogError(f"raw log {path}: camera names must be unique, got {names}")
    return cameras, plan2ego


def _array(value, shape: tuple, path: Path, field: str) -> np.ndarray:
    try:
        out = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        out = None
    if out is None or out.shape != shape or not np.isfinite(out).all():
        raise RawLogError(
            f"raw log {path}: field {field!r} must be a finite array of shape {shape}, got {value}"
        )
    return out


def _pose(record: dict, path: Path, where: str) -> np.ndarray:
    for key in ("translation", "rotation"):
        if key not in record:
            raise RawLogError(f"raw log {path}: {where}: missing field {key!r}")
    xyz = _array(record["translation"], (3,), path, f"{where}.translation")
    quat = _array(record["rotation"], (4,), path, f"{where}.rotation")
    if np.linalg.norm(quat) < 1e-6:
        raise RawLogError(f"raw log {path}: field '{where}.rotation' is a zero quaternion (w, x, y, z)")
    return pose_matrices(xyz, quat)[0]


def read_table(path: Path, columns: tuple[str, ...]) -> tuple[np.ndarray, np.ndarray]:
    """(timestamps_us int64 [R], values float64 [R, len(columns) - 1]) of a CSV with a header row."""
    if not path.is_file():
        raise RawLogMissingError(f"raw log: file {path} not found (docs/raw_logs.md)")
    lines = path.read_text().splitlines()
    header = [h.strip() for h in lines[0].split(",")] if lines else []
    missing = [c for c in columns if c not in header]
    if missing:
        raise RawLogError(f"raw log {path}: missing column(s) {missing} (header: {header})")
    rows = [ln for ln in lines[1:] if ln.strip()]
    index = [header.index(c) for c in columns]
    table = np.zeros((len(rows), len(columns)))
    for r, line in enumerate(rows):
        cells = [c.strip() for c in line.split(",")]
        try:
            table[r] = [float(cells[i]) for i in index]
        except (ValueError, IndexError):
            raise RawLogError(
                f"raw log {path}: row {r + 2}: expected numbers in {list(columns)}, got {line!r}"
            ) from None
    bad = ~np.isfinite(table)
    if bad.any():
        r, c = np.argwhere(bad)[0]
        raise RawLogError(f"raw log {path}: row {r + 2}: field {columns[c]!r} is not finite")
    stamps = table[:, 0].astype(np.int64)
    _check_increasing(stamps, path, lambda i: f"row {i + 2}")
    return stamps, table[:, 1:]


def _check_increasing(stamps: np.ndarray, path: Path, where) -> None:
    steps = np.diff(stamps)
    if (steps <= 0).any():
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise RawLogError(
            f"raw log {path}: timestamps must increase strictly, but {where(i)} has timestamp_us "
            f"{stamps[i]} after {stamps[i - 1]}"
        )


def read_frames(folder: Path, names: list[str]) -> tuple[dict, dict]:
    """Per camera the sorted frame timestamps (from the file names) and files."""
    root = folder / CAMERAS
    if not root.is_dir():
        raise RawLogMissingError(f"raw log: camera folder {root} not found (docs/raw_logs.md)")
    found = sorted(p.name for p in root.iterdir() if p.is_dir())
    if sorted(names) != found:
        raise RawLogError(
            f"raw log {folder}: {root} holds {len(found)} camera folder(s) {found} but {CALIBRATION} "
            f"calibrates {len(names)} camera(s) {names}; each calibrated camera needs one folder and vice versa"
        )
    stamps, files = {}, {}
    for name in names:
        frames = [p for p in (root / name).iterdir() if p.suffix.lower() in FRAME_SUFFIXES]
        if not frames:
            raise RawLogError(f"raw log {root / name}: no frames (.jpg, .jpeg or .png named <timestamp_us>)")
        try:
            pairs = sorted((int(p.stem), p) for p in frames)
        except ValueError:
            bad = next(p for p in frames if not p.stem.lstrip("-").isdigit())
            raise RawLogError(f"raw log {bad}: a frame's file name must be its timestamp_us") from None
        stamps[name] = np.array([t for t, _ in pairs], dtype=np.int64)
        files[name] = [p for _, p in pairs]
        _check_increasing(stamps[name], root / name, lambda i, f=files[name]: f"frame {f[i].name}")
    return stamps, files
