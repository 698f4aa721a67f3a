"""Where 2D ROIs touch the ground: a BEV map of objects' near edges, from boxes and calibration alone.

M (`uad.labels.bev_mask`) keeps only a ROI's direction: its pillars light every cell along the ray.
On flat ground the box's bottom row also gives a distance: the pixel where an object stands on the
road back-projects to one ground point. Each ROI's bottom edge (its bottom row, sampled across its
width) is intersected with the plane z = `ground_z` of the planning frame, and the cells those points
fall in are 1. The label reads no 3D annotation: the same 2D boxes as M, the same `lidar2img`, and
the ground's height under the LiDAR (the rig's mount height), so it stays inside the label-free rule.

A box cut by the image's bottom border places its object too far (its real bottom row lies below the
image): such an object is near the camera, and the map marks the nearest ground the camera sees
in its direction. A bottom row at or above the horizon meets no ground in front and is skipped.
"""

from __future__ import annotations

import torch

from uad.geometry import BevGrid, point_to_cell


def ground_points(
    boxes: torch.Tensor, cam: torch.Tensor, lidar2img: torch.Tensor, ground_z: float, samples: int
):
    """ROIs [M, 4] (x0 y0 x1 y1 px) of cameras `cam` [M] -> ground points [M, samples, 2] (x, y metres,
    planning frame) of their bottom edges, and a flag [M, samples] for points in front of the camera."""
    proj = lidar2img[cam].to(torch.float64)  # (M, 4, 4)
    frac = torch.linspace(0.0, 1.0, samples, dtype=torch.float64, device=boxes.device)
    box = boxes.to(torch.float64)
    u = box[:, None, 0] + frac[None] * (box[:, None, 2] - box[:, None, 0])  # (M, S)
    v = box[:, None, 3].expand_as(u)  # (M, S): the bottom row
    # [u d, v d, d] = P[:3] @ (x, y, z0, 1): two linear equations in (x, y) per pixel
    p0, p1, p2 = proj[:, None, 0], proj[:, None, 1], proj[:, None, 2]  # (M, 1, 4)
    r0 = p0 - u[..., None] * p2  # (M, S, 4)
    r1 = p1 - v[..., None] * p2
    a = torch.stack(
        [torch.stack([r0[..., 0], r0[..., 1]], -1), torch.stack([r1[..., 0], r1[..., 1]], -1)], -2
    )
    b = -torch.stack([r0[..., 2] * ground_z + r0[..., 3], r1[..., 2] * ground_z + r1[..., 3]], -1)
    solvable = torch.linalg.det(a).abs() > 1e-9  # (M, S)
    eye = torch.eye(2, dtype=a.dtype, device=a.device)
    xy = torch.linalg.solve(torch.where(solvable[..., None, None], a, eye), b)  # (M, S, 2)
    point = torch.cat([xy, torch.full_like(xy[..., :1], ground_z), torch.ones_like(xy[..., :1])], -1)
    depth = (p2 * point).sum(-1)  # (M, S): camera depth of the ground point
    return xy.to(boxes.dtype), solvable & (depth > 0)


def ground_contact_mask(
    boxes: torch.Tensor,
    cam: torch.Tensor,
    lidar2img: torch.Tensor,
    grid: BevGrid,
    ground_z: float,
    samples: int = 5,
    label: torch.Tensor | None = None,
    groups: int = 1,
) -> torch.Tensor:
    """uint8 [H, W]: 1 where a ROI's bottom edge meets the ground (`ground_points`), for ROIs `boxes`
    [M, 4] of cameras `cam` [M] and the current frame's lidar2img [Ncam, 4, 4]. With `label` [M] (each
    ROI's group) one map per group instead, [groups, H, W], from one back-projection of all ROIs."""
    if lidar2img.ndim != 3 or lidar2img.shape[-2:] != (4, 4):
        raise ValueError(f"lidar2img must be [Ncam, 4, 4], got {tuple(lidar2img.shape)}")
    mask = torch.zeros(groups, grid.size, grid.size, dtype=torch.uint8, device=lidar2img.device)
    if boxes.numel():
        if int(cam.max()) >= lidar2img.shape[0] or int(cam.min()) < 0:
            raise ValueError(
                f"ROI camera ids must be in [0, {lidar2img.shape[0]}), got {cam.unique().tolist()}"
            )
        device = lidar2img.device
        xy, valid = ground_points(boxes.to(device), cam.to(device), lidar2img, ground_z, samples)
        group = (
            torch.zeros_like(valid, dtype=torch.long)
            if label is None
            else label.to(device)[:, None].expand_as(valid)
        )
        row, col, inside = point_to_cell(xy[valid], grid)
        mask[group[valid][inside], row[inside], col[inside]] = 1
    return mask if label is not None else mask[0]
