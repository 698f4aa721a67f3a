"""Fixtures for the label tests: the ego-centred camera ring, box corners/projection, a tiny dataset."""

import math

import torch

from uad.labels.rig import ring_camera_rig as camera_rig  # noqa: F401  (re-exported for the tests)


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
        self,
        split: str = "val",
        labeler=None,
        num_samples: int = 4,
        height: int = 48,
        width: int = 80,
        queue_length: int = 1,
        delay_s: float = 0.0,
    ):
        self.split, self.labeler = split, labeler
        self.num_samples, self.height, self.width = num_samples, height, width
        self.delay_s = delay_s  # a slow data source, so that a test can kill a job mid-run

    def __len__(self) -> int:
        return self.num_samples

    def sample_token(self, index: int) -> str:
        return f"{self.split}/sample-{index:03d}"

    def __getitem__(self, index: int) -> dict:
        import time

        from uad.data.batch import normalize_images

        time.sleep(self.delay_s)
        gen = torch.Generator().manual_seed(index)
        h, w = self.height, self.width
        boxes = torch.tensor([[w * 0.3, h * 0.3, w * 0.6, h * 0.7]]).repeat(6, 1)
        sample = {
            "images": normalize_images(torch.rand(1, 6, 3, h, w, generator=gen)),
            "lidar2img": camera_rig(h, w)[None],
            "meta": {"token": self.sample_token(index), "image_size": (h, w), "split": self.split},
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


def rig_scene(boxes3d: torch.Tensor, height: int = 90, width: int = 160) -> dict:
    """A sample whose gt_boxes_2d are the rig projections of `boxes3d` [M, 7] (every camera that sees a box)."""
    lidar2img = camera_rig(height, width)
    rows = []
    for inst, box in enumerate(boxes3d.tolist()):
        corners = box_corners(*box)
        homo = torch.cat([corners, torch.ones(8, 1, dtype=corners.dtype)], dim=-1)
        for cam in range(6):
            p = homo @ lidar2img[cam].double().T  # (8, 4)
            if not (p[:, 2] > 0.1).all():
                continue
            uv = p[:, :2] / p[:, 2:3]
            lo = uv.min(0).values.clamp(min=0)
            hi = torch.minimum(uv.max(0).values, torch.tensor([width, height], dtype=uv.dtype))
            if (hi - lo > 1).all():
                rows.append((torch.cat([lo, hi]).float(), cam, inst))
    return {
        "lidar2img": lidar2img[None],
        "meta": {"token": "scene", "image_size": (height, width)},
        "gt_boxes_3d": {
            "boxes": boxes3d.float(),
            "label": torch.zeros(len(boxes3d), dtype=torch.long),
            "instance": torch.arange(len(boxes3d)),
        },
        "gt_boxes_2d": {
            "boxes": torch.stack([r[0] for r in rows]),
            "cam": torch.tensor([r[1] for r in rows]),
            "label": torch.zeros(len(rows), dtype=torch.long),
            "visible": torch.ones(len(rows)),
            "instance": torch.tensor([r[2] for r in rows]),
        },
    }
