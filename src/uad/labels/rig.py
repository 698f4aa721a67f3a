"""A ring of six ego-centred pinhole cameras (nuScenes yaws and fields of view) for label tests/benchmarks.

The cameras sit at the ego origin, so the angle of an image ray seen from the ego equals its angle
seen from the camera: a known-geometry fixture, not a calibration of any real car.
Camera frame: x right, y down, z forward (OpenCV); planning frame: x right, y forward, z up.
"""

from __future__ import annotations

import math

import torch

# heading of each optical axis, degrees CCW from +x (right), in uad.data.batch.CAMERA_NAMES order
CAMERA_HEADINGS = (90.0, 35.0, 145.0, 270.0, 200.0, 340.0)
CAMERA_FOVS = (70.0, 70.0, 70.0, 110.0, 70.0, 70.0)


def ring_camera_rig(height: int = 90, width: int = 160) -> torch.Tensor:
    """lidar2img [6, 4, 4] projecting planning-frame points to pixels of `height` x `width` images."""
    mats = []
    for heading, fov in zip(CAMERA_HEADINGS, CAMERA_FOVS):
        a = math.radians(heading)
        rot = torch.tensor(
            [[math.sin(a), -math.cos(a), 0.0], [0.0, 0.0, -1.0], [math.cos(a), math.sin(a), 0.0]],
            dtype=torch.float64,
        )  # rows: the camera's x, y, z axes in the planning frame
        f = 0.5 * width / math.tan(math.radians(fov) / 2)
        k = torch.tensor([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]], dtype=torch.float64)
        m = torch.eye(4, dtype=torch.float64)
        m[:3, :3] = k @ rot
        mats.append(m)
    return torch.stack(mats).float()
