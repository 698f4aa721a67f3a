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

from uad.data.ego_status import can_ego_status as vectors_ego_status
from uad.data.ego_status import pose_ego_status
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
        return pose_messages(self.api, scene_name)


def pose_messages(api, scene_name: str) -> list[dict]:
    """The scene's CAN `pose` messages from a devkit `NuScenesCanBus` (None: none); [] for a scene
    without CAN data (missing file, or one of the devkit's blacklisted scenes)."""
    if api is None:
        return []
    try:
        return api.get_messages(scene_name, "pose", print_warnings=False)
    except FileNotFoundError:
        return []
    except Exception as err:  # the devkit raises a bare Exception for blacklisted scenes
        if "does not have any CAN bus data" in str(err):
            return []
        raise


def can_ego_status(message: dict, lidar2ego_rot: np.ndarray) -> np.ndarray:
    """One CAN `pose` message -> [6] in the planning frame."""
    return vectors_ego_status(message["vel"], message["accel"], message["rotation_rate"], lidar2ego_rot)
