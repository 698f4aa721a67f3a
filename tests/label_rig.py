"""A six-camera rig with known intrinsics/extrinsics for the label tests (nuScenes-like yaws and FOVs).

Cameras sit at the ego origin so that the angle of an image ray seen from the ego equals its angle
seen from the camera; camera frame: x right, y down, z forward (OpenCV).
"""

import math

import torch

# heading of each optical axis, degrees CCW from +x (right); front looks along +y
CAMERA_HEADINGS = (90.0, 35.0, 145.0, 270.0, 200.0, 340.0)
CAMERA_FOVS = (70.0, 70.0, 70.0, 110.0, 70.0, 70.0)


def camera_rig(height: int = 90, width: int = 160) -> torch.Tensor:
    """lidar2img [6, 4, 4] for images of `height` x `width` pixels."""
    mats = []
    for heading, fov in zip(CAMERA_HEADINGS, CAMERA_FOVS):
        a = math.radians(heading)
        rot = torch.tensor(
            [[math.sin(a), -math.cos(a), 0.0], [0.0, 0.0, -1.0], [math.cos(a), math.sin(a), 0.0]],
            dtype=torch.float64,
        )  # rows: camera x, y, z axes in the planning frame
        f = 0.5 * width / math.tan(math.radians(fov) / 2)
        k = torch.tensor([[f, 0, width / 2], [0, f, height / 2], [0, 0, 1]], dtype=torch.float64)
        m = torch.eye(4, dtype=torch.float64)
        m[:3, :3] = k @ rot
        mats.append(m)
    return torch.stack(mats).float()


def box_corners(x, y, z, l, w, h, yaw) -> torch.Tensor:
    """8 corners [8, 3] of a 3D box (yaw CCW from +x, l along the heading)."""
    dx = torch.tensor([1, 1, -1, -1, 1, 1, -1, -1], dtype=torch.float64) * l / 2
    dy = torch.tensor([1, -1, -1, 1, 1, -1, -1, 1], dtype=torch.float64) * w / 2
    dz = torch.tensor([-1, -1, -1, -1, 1, 1, 1, 1], dtype=torch.float64) * h / 2
    c, s = math.cos(yaw), math.sin(yaw)
    return torch.stack([x + c * dx - s * dy, y + s * dx + c * dy, z + dz], dim=-1)


def project_box(corners: torch.Tensor, lidar2img: torch.Tensor, cam: int) -> torch.Tensor:
    """Tight 2D box [4] (x0 y0 x1 y1) of corners seen by camera `cam` (all corners in front)."""
    homo = torch.cat([corners, torch.ones(len(corners), 1, dtype=corners.dtype)], dim=-1)
    p = homo @ lidar2img[cam].double().T  # (8, 4)
    assert (p[:, 2] > 0).all(), "box must be in front of the camera"
    uv = p[:, :2] / p[:, 2:3]
    return torch.cat([uv.min(0).values, uv.max(0).values]).float()


class RigDataset:
    """A few samples on the rig: noise images, one GT box per camera; for the pseudo-label script tests."""

    def __init__(
        self, split: str = "val", labeler=None, num_samples: int = 4, height: int = 48, width: int = 80
    ):
        self.split, self.labeler = split, labeler
        self.num_samples, self.height, self.width = num_samples, height, width

    def __len__(self) -> int:
        return self.num_samples

    def __getitem__(self, index: int) -> dict:
        from uad.data.batch import normalize_images

        gen = torch.Generator().manual_seed(index)
        h, w = self.height, self.width
        boxes = torch.tensor([[w * 0.3, h * 0.3, w * 0.6, h * 0.7]]).repeat(6, 1)
        sample = {
            "images": normalize_images(torch.rand(1, 6, 3, h, w, generator=gen)),
            "lidar2img": camera_rig(h, w)[None],
            "meta": {"token": f"{self.split}/sample-{index:03d}", "image_size": (h, w), "split": self.split},
            "gt_boxes_2d": {
                "boxes": boxes,
                "cam": torch.arange(6),
                "label": torch.zeros(6, dtype=torch.long),
                "visible": torch.ones(6),
                "instance": torch.arange(6),
            },
        }
        if self.labeler is not None:
            sample.update(self.labeler(sample))
        return sample
