"""The nuScenes six-camera rig on the town's ego car, in the planning (LiDAR) frame.

Mounting positions and yaws follow the nuScenes calibration (converted from the ego frame, x forward
and y left, to the LiDAR frame: x right, y forward, z up, origin `LIDAR_HEIGHT` above the ground).
Cameras are level (no pitch) with square pixels; the principal point is the image centre. Camera axes
follow OpenCV: x right, y down, z forward. `lidar2img` = intrinsics @ (camera <- LiDAR), 4 x 4, for the
configured (resized) image size.
"""

from __future__ import annotations

import math

import numpy as np

from uad.data.batch import CAMERA_NAMES

LIDAR_HEIGHT = 1.84  # metres above the ground (nuScenes LIDAR_TOP)
LIDAR_FORWARD = 0.94  # LiDAR ahead of the rear axle (nuScenes)
# name -> (ego x forward, ego y left, z above ground) metres, yaw (deg, left positive), horizontal FOV (deg)
NUSCENES_MOUNTS = {
    "CAM_FRONT": ((1.70, 0.016, 1.51), 0.0, 70.0),
    "CAM_FRONT_RIGHT": ((1.55, -0.49, 1.50), -55.0, 70.0),
    "CAM_FRONT_LEFT": ((1.52, 0.49, 1.51), 55.0, 70.0),
    "CAM_BACK": ((0.03, 0.003, 1.57), 180.0, 110.0),
    "CAM_BACK_LEFT": ((1.04, 0.48, 1.56), 110.0, 70.0),
    "CAM_BACK_RIGHT": ((1.05, -0.48, 1.56), -110.0, 70.0),
}


class CameraRig:
    """Six cameras: positions [6, 3] and yaws [6] in the LiDAR frame, FOVs [6], image size (H, W)."""

    def __init__(self, image_size: tuple[int, int], names=CAMERA_NAMES):
        h, w = (int(v) for v in image_size)
        if h <= 0 or w <= 0:
            raise ValueError(f"camera rig: image_size must be two positive integers (H, W), got {image_size}")
        self.image_size, self.names = (h, w), tuple(names)
        mounts = [NUSCENES_MOUNTS[n] for n in self.names]
        self.positions = np.array([[-p[1], p[0] - LIDAR_FORWARD, p[2] - LIDAR_HEIGHT] for p, _, _ in mounts])
        self.yaws = np.deg2rad([m[1] for m in mounts])
        self.fovs = np.deg2rad([m[2] for m in mounts])

    def intrinsics(self) -> np.ndarray:
        """[6, 3, 3]: fx = fy = (W / 2) / tan(FOV / 2), principal point at the image centre."""
        h, w = self.image_size
        k = np.zeros((len(self.names), 3, 3))
        k[:, 0, 0] = k[:, 1, 1] = (w / 2) / np.tan(self.fovs / 2)
        k[:, 0, 2], k[:, 1, 2], k[:, 2, 2] = w / 2, h / 2, 1.0
        return k

    def rotations(self) -> np.ndarray:
        """[6, 3, 3] camera -> LiDAR rotations (columns: camera x, y, z axes in the LiDAR frame)."""
        c, s = np.cos(self.yaws), np.sin(self.yaws)
        x_axis = np.stack([c, s, np.zeros_like(c)], -1)  # image right
        y_axis = np.tile([0.0, 0.0, -1.0], (len(c), 1))  # image down
        z_axis = np.stack([-s, c, np.zeros_like(c)], -1)  # optical axis (yaw 0 looks along +y)
        return np.stack([x_axis, y_axis, z_axis], -1)

    def cam2lidar(self) -> np.ndarray:
        t = np.tile(np.eye(4), (len(self.names), 1, 1))
        t[:, :3, :3], t[:, :3, 3] = self.rotations(), self.positions
        return t

    def lidar2cam(self) -> np.ndarray:
        r = self.rotations()
        t = np.tile(np.eye(4), (len(self.names), 1, 1))
        t[:, :3, :3] = r.transpose(0, 2, 1)
        t[:, :3, 3] = -np.einsum("nji,nj->ni", r, self.positions)
        return t

    def lidar2img(self) -> np.ndarray:
        """[6, 4, 4] LiDAR (planning frame) -> homogeneous pixels of the resized image."""
        k = np.tile(np.eye(4), (len(self.names), 1, 1))
        k[:, :3, :3] = self.intrinsics()
        return k @ self.lidar2cam()

    def coverage_deg(self) -> list[tuple[float, float]]:
        """Azimuth interval (deg, counter-clockwise from the forward axis) that each camera sees."""
        return [(math.degrees(y - f / 2), math.degrees(y + f / 2)) for y, f in zip(self.yaws, self.fovs)]
