"""Ego status (DESIGN.md §3 `ego_status`: vx, vy, ax, ay, yaw rate, speed in the planning frame) from
CAN / IMU vectors or, without them, from finite differences of the keyframe ego poses.

Shared by nuScenes (its CAN bus expansion) and raw logs (their optional can.csv), so both sources
give the same numbers from the same measurements.
"""

from __future__ import annotations

import numpy as np


def can_ego_status(vel, accel, rotation_rate, lidar2ego_rot: np.ndarray) -> np.ndarray:
    """Ego-frame vectors [3] (x forward, y left, z up) -> [6] in the planning frame (rotated by R^T)."""
    to_plan = lidar2ego_rot.T
    v = to_plan @ np.asarray(vel, dtype=np.float64)
    a = to_plan @ np.asarray(accel, dtype=np.float64)
    w = to_plan @ np.asarray(rotation_rate, dtype=np.float64)
    return np.array([v[0], v[1], a[0], a[1], w[2], np.hypot(v[0], v[1])])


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
