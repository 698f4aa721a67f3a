"""Annotation boxes in the planning frame: 3D boxes, BEV footprints and per-camera 2D projections.

nuScenes stores a box as centre, size (w, l, h) and a quaternion whose x axis is the object's heading.
In the planning frame the yaw is that axis' heading, counter-clockwise from +x (the convention of
`uad.geometry.rasterize_boxes`: a car driving forward, along +y, has yaw = pi / 2).
"""

from __future__ import annotations

import numpy as np
import torch

from uad.data.poses import quaternion_matrices

# corner signs along (length, width, height); edges join corners that differ in one sign
_SIGNS = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=np.float64)
_EDGES = np.array(
    [(a, b) for a in range(8) for b in range(a + 1, 8) if np.abs(_SIGNS[a] - _SIGNS[b]).sum() == 2]
)


def boxes_in_plan(
    center: np.ndarray, size: np.ndarray, rotation: np.ndarray, global2plan: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Global boxes -> (x, y, z, l, w, h, yaw [M, 7], full rotation [M, 3, 3]) in the planning frame."""
    rot = global2plan[:3, :3] @ quaternion_matrices(rotation.reshape(-1, 4))  # (M, 3, 3)
    xyz = center.reshape(-1, 3) @ global2plan[:3, :3].T + global2plan[:3, 3]
    w, l, h = size.reshape(-1, 3).T.astype(np.float64)
    yaw = np.arctan2(rot[:, 1, 0], rot[:, 0, 0])
    return np.c_[xyz, l, w, h, yaw], rot


def box_corners(boxes7: np.ndarray, rot: np.ndarray) -> np.ndarray:
    """Corners [M, 8, 3] from planning-frame boxes [M, 7] and their rotations [M, 3, 3]."""
    half = 0.5 * boxes7[:, None, 3:6] * _SIGNS[None]  # (M, 8, 3) in the object frame
    return boxes7[:, None, :3] + np.einsum("mij,mkj->mki", rot, half)


def project_boxes(
    corners: np.ndarray, lidar2img: np.ndarray, image_size: tuple[int, int], near: float = 0.1
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per-camera 2D boxes of 3D boxes: (boxes [P, 4] x0 y0 x1 y1, cam [P], box index [P]).

    The box is clipped against the camera's near plane (corners in front plus edge crossings), its
    projection's bounding rectangle is clipped to the image, and empty results are dropped.
    """
    height, width = image_size
    m = corners.shape[0]
    homo = np.concatenate([corners, np.ones((m, 8, 1))], axis=-1)  # (M, 8, 4)
    proj = np.einsum("nij,mkj->nmki", lidar2img, homo)  # (N, M, 8, 4): u*d, v*d, d, 1
    da, db = proj[..., _EDGES[:, 0], 2], proj[..., _EDGES[:, 1], 2]  # (N, M, 12)
    crosses = (da - near) * (db - near) < 0
    s = np.where(crosses, (near - da) / np.where(crosses, db - da, 1.0), 0.0)[..., None]
    cut = proj[..., _EDGES[:, 0], :] + s * (proj[..., _EDGES[:, 1], :] - proj[..., _EDGES[:, 0], :])
    points = np.concatenate([proj, cut], axis=2)  # (N, M, 20, 4)
    valid = np.concatenate([proj[..., 2] >= near, crosses], axis=2)  # (N, M, 20)
    depth = np.where(valid, points[..., 2], 1.0)
    u, v = points[..., 0] / depth, points[..., 1] / depth
    inf = np.inf
    x0 = np.where(valid, u, inf).min(-1).clip(0, width)
    x1 = np.where(valid, u, -inf).max(-1).clip(0, width)
    y0 = np.where(valid, v, inf).min(-1).clip(0, height)
    y1 = np.where(valid, v, -inf).max(-1).clip(0, height)
    keep = valid.any(-1) & (x1 > x0) & (y1 > y0)  # (N, M)
    cam, idx = np.nonzero(keep)
    boxes = np.stack([x0[cam, idx], y0[cam, idx], x1[cam, idx], y1[cam, idx]], axis=-1).reshape(-1, 4)
    return boxes, cam, idx


def footprints(boxes7: np.ndarray) -> torch.Tensor:
    """BEV footprints (x, y, l, w, yaw) [M, 5] for `uad.geometry.rasterize_boxes`."""
    return torch.from_numpy(boxes7[:, [0, 1, 3, 4, 6]].copy())
