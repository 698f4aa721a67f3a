"""Ego status (DESIGN.md §3 `ego_status`) from the CAN bus expansion, with a pose-based fallback.

The CAN bus `pose` messages (50 Hz) carry `vel`, `accel` and `rotation_rate` in the ego vehicle frame
(x forward, y left, z up); they are rotated into the planning frame (LIDAR_TOP: x right, y forward)
with the LiDAR calibration, and the message nearest to the keyframe is used. Scenes the CAN bus does
not cover (the devkit's blacklist, a missing file, or a keyframe more than `max_gap_s` from any
message) fall back to finite differences of the keyframe ego poses, and the index records which
source each keyframe used.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
from nuscenes.can_bus.can_bus_api import NuScenesCanBus

from uad.data.nuscenes.errors import check_can_bus_dir


class EgoStatusReader:
    """Per-scene ego status in the planning frame: [K, 6] = vx, vy, ax, ay, yaw_rate, speed."""

    def __init__(self, can_root: str | Path, require: bool = True, max_gap_s: float = 0.5):
        can_root = Path(can_root)
        self.max_gap_s = float(max_gap_s)
        self.dir_found = (can_root / "can_bus").is_dir()
        if not self.dir_found:
            if require:
                check_can_bus_dir(can_root)
            warnings.warn(
                f"nuScenes: no CAN bus folder {can_root / 'can_bus'} (require_can_bus=false): ego_status "
                "of every scene comes from ego-pose finite differences",
                stacklevel=2,
            )
            self.api = None
        else:
            self.api = NuScenesCanBus(dataroot=str(can_root))

    def scene(
        self,
        scene_name: str,
        timestamps_us: np.ndarray,
        lidar2ego: np.ndarray,
        ego2global: np.ndarray,
        lidar2global: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """(status float32 [K, 6], from_can_bus bool [K]) for one scene's keyframes in time order."""
        status = pose_ego_status(timestamps_us * 1e-6, ego2global, lidar2global)
        from_can = np.zeros(len(timestamps_us), dtype=bool)
        messages = self._pose_messages(scene_name)
        if messages:
            utime = np.array([m["utime"] for m in messages], dtype=np.float64)
            nearest = np.abs(utime[None, :] - timestamps_us[:, None]).argmin(axis=1)  # (K,)
            from_can = np.abs(utime[nearest] - timestamps_us) <= self.max_gap_s * 1e6
            for k in np.flatnonzero(from_can):
                status[k] = can_ego_status(messages[nearest[k]], lidar2ego[k, :3, :3])
        return status.astype(np.float32), from_can

    def _pose_messages(self, scene_name: str) -> list[dict]:
        if self.api is None:
            return []
        try:
            return self.api.get_messages(scene_name, "pose", print_warnings=False)
        except FileNotFoundError:
            return []
        except Exception as err:  # the devkit raises a bare Exception for blacklisted scenes
            if "does not have any CAN bus data" in str(err):
                return []
            raise


def can_ego_status(message: dict, lidar2ego_rot: np.ndarray) -> np.ndarray:
    """One CAN `pose` message -> [6] in the planning frame (ego-frame vectors rotated by R_lidar2ego^T)."""
    to_plan = lidar2ego_rot.T
    vel = to_plan @ np.asarray(message["vel"], dtype=np.float64)
    acc = to_plan @ np.asarray(message["accel"], dtype=np.float64)
    omega = to_plan @ np.asarray(message["rotation_rate"], dtype=np.float64)
    return np.array([vel[0], vel[1], acc[0], acc[1], omega[2], np.hypot(vel[0], vel[1])])


def pose_ego_status(times_s: np.ndarray, ego2global: np.ndarray, lidar2global: np.ndarray) -> np.ndarray:
    """Fallback: finite differences of the ego poses over the keyframes, [K, 6] float64.

    Velocity and acceleration are global-frame derivatives of the ego origin, rotated into each
    keyframe's planning frame; the yaw rate is the derivative of the unwrapped ego yaw.
    """
    count = len(times_s)
    status = np.zeros((count, 6))
    if count < 2:
        return status
    pos = ego2global[:, :3, 3]
    vel = np.gradient(pos, times_s, axis=0)  # (K, 3) global
    acc = np.gradient(vel, times_s, axis=0)
    yaw = np.unwrap(np.arctan2(ego2global[:, 1, 0], ego2global[:, 0, 0]))
    yaw_rate = np.gradient(yaw, times_s)
    to_plan = np.transpose(lidar2global[:, :3, :3], (0, 2, 1))  # (K, 3, 3) global -> planning
    vel_p = np.einsum("kij,kj->ki", to_plan, vel)
    acc_p = np.einsum("kij,kj->ki", to_plan, acc)
    status[:, 0:2] = vel_p[:, :2]
    status[:, 2:4] = acc_p[:, :2]
    status[:, 4] = yaw_rate
    status[:, 5] = np.hypot(vel_p[:, 0], vel_p[:, 1])
    return status
