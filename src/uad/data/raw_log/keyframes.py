"""From a read raw log to per-keyframe arrays: the 2 Hz keyframes, each camera's matched frame, the
planning frame's pose at each keyframe and every camera's projection.

- Keyframes are frames of the *reference camera* (the first in calibration.json) inside the ego-pose
  span, thinned to the keyframe rate: a frame becomes a keyframe when it is at least
  `interval - tolerance` after the previous one (a 12 Hz camera gives every 6th frame; a log recorded
  at 2 Hz, like nuScenes keyframes, keeps every frame).
- Every other camera contributes its frame nearest to the keyframe; one farther than `tolerance` is
  an error naming the camera, the keyframe timestamp and the tolerance.
- A log with `keyframes.csv` lists its keyframes and each camera's frame of them instead (a nuScenes
  export: the LIDAR_TOP sample times, which the cameras precede by up to ~45 ms); nothing is thinned
  or matched, and the trajectory steps by the listed keyframes (`future_times`), as nuScenes' does.
- Poses at any time are interpolated (`uad.data.poses.interpolate_poses`); as in nuScenes, each
  camera's projection goes through the ego pose at *its own* frame time (motion compensation), the
  planning frame through the pose at the keyframe time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uad.data.poses import interpolate_poses, rigid_inverse
from uad.data.raw_log.errors import RawLogError
from uad.data.raw_log.reader import KEYFRAMES, POSES, RawLog


@dataclass
class Keyframes:
    times_us: np.ndarray  # [K] int64 (the reference camera's frame times, or keyframes.csv's)
    files: list[list]  # [K][N] matched frame files
    frame_us: np.ndarray  # [K, N] int64 matched frame times
    ego2global: np.ndarray  # [K, 4, 4] at the keyframe times
    lidar2global: np.ndarray  # [K, 4, 4] planning frame -> world
    cam_from_lidar: np.ndarray  # [K, N, 4, 4] current planning frame -> each camera at its frame time
    listed: bool = False  # from keyframes.csv: the future steps are the next keyframes


def future_times(keys: Keyframes, k: int, steps: int, interval_us: int, end_us: int):
    """(times [steps] int64, valid [steps] bool) of keyframe k's future trajectory points: the next
    listed keyframes (valid while the log has them), else every `interval_us` (valid up to `end_us`)."""
    if keys.listed:
        after = np.arange(k + 1, k + 1 + steps)
        valid = after < len(keys.times_us)
        return keys.times_us[np.minimum(after, len(keys.times_us) - 1)], valid
    times = keys.times_us[k] + interval_us * np.arange(1, steps + 1)
    return times, times <= end_us


def select_keyframes(log: RawLog, interval_s: float, tolerance_s: float) -> np.ndarray:
    """Keyframe times [K] (int64 us): the reference camera's frames in the pose span, thinned."""
    ref = log.cameras[0].name
    stamps = log.frame_us[ref]
    inside = stamps[(stamps >= log.pose_us[0]) & (stamps <= log.pose_us[-1])]
    if len(inside) == 0:
        raise RawLogError(
            f"raw log {log.folder}: no frame of the reference camera {ref} (the first in calibration.json) "
            f"lies within the ego poses of {POSES} [{log.pose_us[0]}, {log.pose_us[-1]}] us"
        )
    step = int(round((interval_s - tolerance_s) * 1e6))
    keep = [int(inside[0])]
    for t in inside[1:]:
        if t - keep[-1] >= step:
            keep.append(int(t))
    return np.array(keep, dtype=np.int64)


def match_frames(log: RawLog, times_us: np.ndarray, tolerance_s: float) -> tuple[np.ndarray, list]:
    """Per keyframe and camera the nearest frame: (times [K, N] int64, files [K][N])."""
    tol = int(round(tolerance_s * 1e6))
    stamps, files = np.zeros((len(times_us), len(log.cameras)), dtype=np.int64), [[] for _ in times_us]
    for n, cam in enumerate(log.cameras):
        frames = log.frame_us[cam.name]
        right = np.searchsorted(frames, times_us).clip(1, len(frames) - 1)
        left = right - 1
        if len(frames) == 1:
            left = right = np.zeros_like(right)
        nearest = np.where(np.abs(frames[left] - times_us) <= np.abs(frames[right] - times_us), left, right)
        gap = np.abs(frames[nearest] - times_us)
        if (gap > tol).any():
            k = int(np.flatnonzero(gap > tol)[0])
            raise RawLogError(
                f"raw log {log.folder}: camera {cam.name} has no frame within the tolerance {tolerance_s} s "
                f"(data.dataset.match_tolerance_s) of keyframe timestamp {times_us[k]} us; its nearest "
                f"frame is {frames[nearest[k]]} us ({gap[k] * 1e-6:.3f} s away)"
            )
        stamps[:, n] = frames[nearest]
        for k, i in enumerate(nearest):
            files[k].append(log.frame_files[cam.name][i])
    return stamps, files


def ego_poses(log: RawLog, times_us: np.ndarray) -> np.ndarray:
    """Ego -> world [len, 4, 4] at times clipped to the pose span (a camera frame may sit a few ms
    outside it, within the matching tolerance)."""
    query = np.clip(np.asarray(times_us), log.pose_us[0], log.pose_us[-1])
    return interpolate_poses(
        log.pose_us.astype(np.float64), log.pose_xyz, log.pose_quat, query.astype(np.float64)
    )


def listed_frames(log: RawLog) -> list:
    """Per keyframe of keyframes.csv the files of its frames [K][N]; every listed frame must exist and
    every keyframe lie in the ego-pose span."""
    path = log.folder / KEYFRAMES
    if len(log.keyframe_us) == 0:
        raise RawLogError(f"raw log {path}: lists no keyframe")
    outside = (log.keyframe_us < log.pose_us[0]) | (log.keyframe_us > log.pose_us[-1])
    if outside.any():
        r = int(np.flatnonzero(outside)[0])
        raise RawLogError(
            f"raw log {path}: row {r + 2}: keyframe timestamp_us {log.keyframe_us[r]} lies outside the ego "
            f"poses of {POSES} [{log.pose_us[0]}, {log.pose_us[-1]}] us"
        )
    files = [[] for _ in log.keyframe_us]
    for n, cam in enumerate(log.cameras):
        index = {int(t): i for i, t in enumerate(log.frame_us[cam.name])}
        for r, stamp in enumerate(log.keyframe_frames_us[:, n]):
            if int(stamp) not in index:
                raise RawLogError(
                    f"raw log {path}: row {r + 2}: column {cam.name!r} names frame {stamp}, which "
                    f"{log.folder / 'cameras' / cam.name} does not have"
                )
            files[r].append(log.frame_files[cam.name][index[int(stamp)]])
    return files


def build_keyframes(log: RawLog, interval_s: float = 0.5, tolerance_s: float = 0.05) -> Keyframes:
    listed = log.keyframe_us is not None
    if listed:
        times, frame_us, files = log.keyframe_us, log.keyframe_frames_us, listed_frames(log)
    else:
        times = select_keyframes(log, interval_s, tolerance_s)
        frame_us, files = match_frames(log, times, tolerance_s)
    ego2global = ego_poses(log, times)
    lidar2global = ego2global @ log.plan2ego
    k, n = frame_us.shape
    cam2ego = np.stack([c.cam2ego for c in log.cameras])  # (N, 4, 4)
    cam2global = ego_poses(log, frame_us.reshape(-1)).reshape(k, n, 4, 4) @ cam2ego[None]
    cam_from_lidar = rigid_inverse(cam2global) @ lidar2global[:, None]
    if not np.isfinite(cam_from_lidar).all():
        raise RawLogError(f"raw log {log.folder}: non-finite camera projection (check calibration.json)")
    return Keyframes(times, files, frame_us, ego2global, lidar2global, cam_from_lidar, listed)
