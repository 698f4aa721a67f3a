"""A rig of level pinhole cameras on the town's ego car, in the planning (LiDAR) frame.

The rig is data (`uad.data.rig`, conf/rig/): mounts in the ego frame (x forward, y left, z up above the
ground) are converted to the planning frame (x right, y forward, z up, origin at the rig's LiDAR
mount, `lidar_height` above the ground). The town's simulated ego point *is* that LiDAR origin.
Cameras are level (no pitch) with square pixels; the principal point is the image centre. Camera axes
follow OpenCV: x right, y down, z forward. `lidar2img` = intrinsics @ (camera <- LiDAR), 4 x 4, for the
configured (resized) image size.
"""

from __future__ import annotations

import math

import numpy as np

from uad.data.rig import Rig, load_rig

LIDAR_HEIGHT = 1.84  # metres above the ground of the default rig's LiDAR (nuScenes LIDAR_TOP)


class CameraRig:
    """N cameras: positions [N, 3] and yaws [N] in the LiDAR frame, FOVs [N], image size (H, W).

    `rig` is a `uad.data.rig.Rig` or what `load_rig` reads (default: the nuScenes six cameras);
    `names` keeps a subset of its cameras, in that order."""

    def __init__(self, image_size: tuple[int, int], names=None, rig="nuscenes"):
        h, w = (int(v) for v in image_size)
        if h <= 0 or w <= 0:
            raise ValueError(f"camera rig: image_size must be two positive integers (H, W), got {image_size}")
        self.rig: Rig = load_rig(rig)
        self.image_size = (h, w)
        self.names = self.rig.names if names is None else tuple(names)
        unknown = [n for n in self.names if n not in self.rig.names]
        if unknown:
            raise KeyError(
                f"camera rig {self.rig.name}: no camera(s) {unknown}; it has {list(self.rig.names)}"
            )
        mounts = [self.rig.cameras[self.rig.names.index(n)] for n in self.names]
        lx, ly, lz = self.rig.lidar
        self.lidar_height = lz
        self.positions = np.array([[-(m.y - ly), m.x - lx, m.z - lz] for m in mounts])
        self.yaws = np.deg2rad([m.yaw_deg for m in mounts])
        self.fovs = np.deg2rad([m.fov_deg for m in mounts])

    def intrinsics(self) -> np.ndarray:
        """[N, 3, 3]: fx = fy = (W / 2) / tan(FOV / 2), principal point at the image centre."""
        h, w = self.image_size
        k = np.zeros((len(self.names), 3, 3))
        k[:, 0, 0] = k[:, 1, 1] = (w / 2) / np.tan(self.fovs / 2)
        k[:, 0, 2], k[:, 1, 2], k[:, 2, 2] = w / 2, h / 2, 1.0
        return k

    def rotations(self) -> np.ndarray:
        """[N, 3, 3] camera -> LiDAR rotations (columns: camera x, y, z axes in the LiDAR frame)."""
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
        """[N, 4, 4] LiDAR (planning frame) -> homogeneous pixels of the resized image."""
        k = np.tile(np.eye(4), (len(self.names), 1, 1))
        k[:, :3, :3] = self.intrinsics()
        return k @ self.lidar2cam()

    def coverage_deg(self) -> list[tuple[float, float]]:
        """Azimuth interval (deg, counter-clockwise from the forward axis) that each camera sees."""
        return [(math.degrees(y - f / 2), math.degrees(y + f / 2)) for y, f in zip(self.yaws, self.fovs)]
