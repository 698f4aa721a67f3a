"""BEV object mask M from 2D ROIs (DESIGN.md §5, paper Fig. 3).

Without depth, an ROI in an image back-projects to a sector of the BEV plane. M samples that sector:
every BEV cell carries a pillar of 3D points at fixed heights of the planning frame, each point is
projected into every camera with `lidar2img`, and the cell is 1 when any point lands in front of a
camera and inside one of that camera's ROIs. Everything is one batched projection and one batched
box test per pillar height, so the same code runs in DataLoader workers and on the accelerator.
"""

from __future__ import annotations

import torch

from uad.geometry import BevGrid

# points closer to the image plane than this (metres of camera depth) count as behind the camera
MIN_DEPTH = 1e-2


def pillar_points(grid: BevGrid, heights, dtype=torch.float32, device=None) -> torch.Tensor:
    """Homogeneous pillar points of every cell: [Z, H*W, 4] (x, y, z, 1) in the planning frame."""
    xy = grid.cell_xy(dtype).to(device).reshape(-1, 2)  # (H*W, 2)
    z = torch.as_tensor(heights, dtype=dtype, device=device)  # (Z,)
    n = xy.shape[0]
    return torch.cat(
        [
            xy.expand(len(z), n, 2),
            z[:, None, None].expand(len(z), n, 1),
            torch.ones(len(z), n, 1, dtype=dtype, device=device),
        ],
        dim=-1,
    )  # (Z, H*W, 4)


def boxes_per_camera(boxes: torch.Tensor, cam: torch.Tensor, num_cameras: int) -> torch.Tensor:
    """ROIs [M, 4] with camera ids [M] -> padded [Ncam, Mmax, 4]; padding is an empty box (never hit)."""
    counts = torch.bincount(cam, minlength=num_cameras)  # (Ncam,)
    m_max = max(int(counts.max()) if cam.numel() else 0, 1)
    order = torch.argsort(cam, stable=True)
    starts = torch.cumsum(counts, 0) - counts
    slot = torch.arange(cam.numel(), device=cam.device) - starts[cam[order]]
    empty = torch.tensor([float("inf"), float("inf"), float("-inf"), float("-inf")], dtype=boxes.dtype)
    out = empty.to(boxes.device).repeat(num_cameras, m_max, 1)  # (Ncam, Mmax, 4)
    out[cam[order], slot] = boxes[order]
    return out


def bev_object_mask(
    boxes: torch.Tensor,
    cam: torch.Tensor,
    lidar2img: torch.Tensor,
    grid: BevGrid,
    pillar_heights=(-1.0, 0.0, 1.0, 2.0, 3.0),
) -> torch.Tensor:
    """M: uint8 [H, W] for ROIs `boxes` [M, 4] (x0 y0 x1 y1 px) of cameras `cam` [M], lidar2img [Ncam, 4, 4].

    Memory is Ncam x (most ROIs in one camera) x H*W booleans per pillar height.
    """
    if lidar2img.ndim != 3 or lidar2img.shape[-2:] != (4, 4):
        raise ValueError(f"lidar2img must be [Ncam, 4, 4], got {tuple(lidar2img.shape)}")
    device = lidar2img.device
    mask = torch.zeros(grid.size * grid.size, dtype=torch.bool, device=device)
    if boxes.numel() == 0:
        return mask.view(grid.size, grid.size).to(torch.uint8)
    num_cams = lidar2img.shape[0]
    if int(cam.max()) >= num_cams or int(cam.min()) < 0:
        raise ValueError(f"ROI camera ids must be in [0, {num_cams}), got {cam.unique().tolist()}")
    padded = boxes_per_camera(boxes.to(device, torch.float32), cam.to(device), num_cams)  # (Ncam, Mmax, 4)
    padded = padded[:, :, None, :]  # (Ncam, Mmax, 1, 4)
    proj = lidar2img.to(torch.float32)
    for points in pillar_points(grid, pillar_heights, device=device):  # (H*W, 4) per height
        cam_pts = torch.einsum("cij,nj->cni", proj, points)  # (Ncam, H*W, 4)
        depth = cam_pts[..., 2]
        front = depth > MIN_DEPTH  # (Ncam, H*W)
        uv = cam_pts[..., :2] / depth.clamp(min=MIN_DEPTH)[..., None]  # (Ncam, H*W, 2)
        u, v = uv[:, None, :, 0], uv[:, None, :, 1]  # (Ncam, 1, H*W)
        inside = (
            (u >= padded[..., 0]) & (u <= padded[..., 2]) & (v >= padded[..., 1]) & (v <= padded[..., 3])
        )  # (Ncam, Mmax, H*W)
        mask |= (inside.any(dim=1) & front).any(dim=0)
    return mask.view(grid.size, grid.size).to(torch.uint8)
