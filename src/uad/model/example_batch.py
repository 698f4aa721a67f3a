"""A self-contained random batch per `uad.data.batch.SAMPLE_SPEC`, for tests, benchmarks and smoke runs.

The camera rig is a ring of pinhole cameras with the nuScenes yaws (FRONT looks along +y), by default
all six in the nuScenes order, so every BEV cell is seen by at least one camera (`cameras` picks a
subset by name: any rig size the model must handle); images are noise, M comes from random boxes and the
trajectory is a constant-speed, constant-curvature arc. Deterministic given `seed`.
"""

from __future__ import annotations

import math

import torch

from uad.data.batch import CAMERA_NAMES, EGO_STATUS_FIELDS, NUM_FUTURE_STEPS, ROI_SPEC
from uad.geometry import BevGrid, command_from_trajectory, rasterize_boxes

# yaw of each camera's optical axis, degrees counter-clockwise from +y (forward)
CAMERA_YAWS = {
    "CAM_FRONT": 0.0,
    "CAM_FRONT_RIGHT": -55.0,
    "CAM_FRONT_LEFT": 55.0,
    "CAM_BACK": 180.0,
    "CAM_BACK_LEFT": 110.0,
    "CAM_BACK_RIGHT": -110.0,
}
CAMERA_FOV = {"CAM_BACK": 110.0}  # horizontal field of view; others 70 degrees
DT = 0.5  # seconds between keyframes


def ring_lidar2img(image_hw: tuple[int, int], height: float = -0.3, cameras=CAMERA_NAMES) -> torch.Tensor:
    """[N, 4, 4] projection from the planning frame (x right, y fwd, z up) to pixels of an H x W image."""
    h, w = image_hw
    mats = []
    for name in cameras:
        a = math.radians(90.0 + CAMERA_YAWS[name])
        fwd = torch.tensor([math.cos(a), math.sin(a), 0.0])
        right = torch.tensor([math.sin(a), -math.cos(a), 0.0])
        down = torch.tensor([0.0, 0.0, -1.0])
        rot = torch.stack([right, down, fwd])  # (3, 3) world -> camera axes
        centre = torch.tensor([0.0, 0.0, height])
        extr = torch.eye(4)
        extr[:3, :3], extr[:3, 3] = rot, -rot @ centre
        f = 0.5 * w / math.tan(math.radians(CAMERA_FOV.get(name, 70.0)) / 2)
        intr = torch.eye(4)
        intr[0, 0], intr[1, 1], intr[0, 2], intr[1, 2] = f, f, w / 2, h / 2
        mats.append(intr @ extr)
    return torch.stack(mats)


def example_batch(
    batch_size: int = 2,
    queue: int = 2,
    image_hw: tuple[int, int] = (128, 224),
    bev_size: int = 50,
    half_range: float = 51.2,
    seed: int = 0,
    cameras=CAMERA_NAMES,
) -> dict:
    """A collated batch with every model input and training target (no eval-only keys)."""
    g = torch.Generator().manual_seed(seed)
    grid = BevGrid(bev_size, half_range)
    speed = 2.0 + 8.0 * torch.rand(batch_size, generator=g)  # (B,) m/s
    curvature = (torch.rand(batch_size, generator=g) - 0.5) * 0.08  # (B,) 1/m
    s = speed[:, None] * DT * torch.arange(1, NUM_FUTURE_STEPS + 1)  # (B, T) arc length
    heading = curvature[:, None] * s
    safe_k = torch.where(curvature.abs() < 1e-6, torch.full_like(curvature, 1e-6), curvature)[:, None]
    traj = torch.stack([(1 - heading.cos()) / safe_k * -1.0, heading.sin() / safe_k], -1)  # (B, T, 2)
    mask = torch.ones(batch_size, NUM_FUTURE_STEPS)
    if batch_size > 1:
        mask[-1, -2:] = 0  # one sample whose scene ends early
    ego_motion = torch.eye(4).repeat(batch_size, queue, 1, 1)
    ego_motion[:, :, 1, 3] = -speed[:, None] * DT * torch.arange(queue - 1, -1, -1)  # history lies behind
    ego_status = torch.zeros(batch_size, len(EGO_STATUS_FIELDS))
    ego_status[:, 1], ego_status[:, 5] = speed, speed
    ego_status[:, 4] = curvature * speed
    masks = []
    for _ in range(batch_size):
        boxes = torch.rand(6, 5, generator=g) * torch.tensor([2 * half_range, 2 * half_range, 4, 2, math.pi])
        boxes[:, :2] -= half_range
        boxes[:, 2:4] += torch.tensor([2.0, 1.5])
        masks.append(rasterize_boxes(boxes, grid).to(torch.uint8))
    return {
        "images": torch.randn(batch_size, queue, len(cameras), 3, *image_hw, generator=g),
        "lidar2img": ring_lidar2img(image_hw, cameras=cameras)[None, None].repeat(batch_size, queue, 1, 1, 1),
        "ego_motion": ego_motion,
        "ego_status": ego_status,
        "command": command_from_trajectory(traj, mask),
        "gt_traj": traj,
        "gt_traj_mask": mask,
        "bev_mask": torch.stack(masks),
        "rois": [
            {k: torch.zeros(0, *shape, dtype=dtype) for k, (dtype, shape) in ROI_SPEC.items()}
            for _ in range(batch_size)
        ],
    }


def toy_config(**overrides) -> dict:
    """A seconds-fast model config for tests (ResNet-18, 64x112 input, 20x20 BEV, C=32, K=90)."""
    cfg = {
        "bev_size": 20,
        "half_range": 51.2,
        "channels": 32,
        "theta": 4.0,
        "image_size": [64, 112],
        "backbone": {"name": "resnet18", "frozen_stages": -1, "norm_eval": False},
        "encoder": {"layers": 1, "heads": 2, "points": 1, "temporal_points": 2, "ffn_dim": 64},
        "perception": {"heads": 2, "ffn_dim": 64},
        "decoder": {"heads": 2},
        "planner": {"heads": 2},
    }
    for key, value in overrides.items():
        if isinstance(value, dict):
            cfg[key] = {**cfg.get(key, {}), **value}
        else:
            cfg[key] = value
    return cfg
