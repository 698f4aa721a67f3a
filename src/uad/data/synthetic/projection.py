"""Boxes in the planning frame -> corners -> image rectangles, clipped at the camera's near plane.

The rectangle of a box is the bounding box of the projection of the box *after* cutting off what lies
behind the near plane (corners in front plus the points where edges cross the plane), clipped to the
image. The renderer uses it to limit its ray tests and the dataset uses it for the GT 2D boxes, so
both agree on which pixels a box can cover.
"""

from __future__ import annotations

import numpy as np

NEAR = 0.1
# corner c has signs ((c >> 2) & 1, (c >> 1) & 1, c & 1) over (x, y, z); edges join corners one bit apart
_SIGNS = np.array([[(c >> 2) & 1, (c >> 1) & 1, c & 1] for c in range(8)], dtype=np.float64) * 2 - 1
EDGES = np.array([(a, b) for a in range(8) for b in range(a + 1, 8) if bin(a ^ b).count("1") == 1])


def box_corners(boxes: np.ndarray) -> np.ndarray:
    """Boxes [M, 7] (x, y, z, l, w, h, yaw; l along the yaw axis) -> corners [M, 8, 3]."""
    boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 7)
    local = _SIGNS[None] * 0.5 * boxes[:, None, 3:6]  # (M, 8, 3)
    c, s = np.cos(boxes[:, 6])[:, None], np.sin(boxes[:, 6])[:, None]
    x = c * local[..., 0] - s * local[..., 1]
    y = s * local[..., 0] + c * local[..., 1]
    return np.stack([x, y, local[..., 2]], -1) + boxes[:, None, :3]


def image_rects(corners: np.ndarray, lidar2cam: np.ndarray, intrinsics: np.ndarray, image_size) -> tuple:
    """Corners [M, 8, 3] -> rectangles [N, M, 4] (x0, y0, x1, y1 pixels) and in-view flags [N, M].

    lidar2cam [N, 4, 4], intrinsics [N, 3, 3]. A box is in view when part of it lies in front of the
    near plane and its clipped rectangle has positive area inside the image.
    """
    h, w = image_size
    rot, trans = lidar2cam[:, :3, :3], lidar2cam[:, :3, 3]
    cam = np.einsum("nij,mkj->nmki", rot, corners) + trans[:, None, None]  # (N, M, 8, 3)
    a, b = cam[:, :, EDGES[:, 0]], cam[:, :, EDGES[:, 1]]  # (N, M, 12, 3)
    za, zb = a[..., 2], b[..., 2]
    crosses = (za > NEAR) != (zb > NEAR)
    f = np.where(crosses, (NEAR - za) / np.where(crosses, zb - za, 1.0), 0.0)
    cut = a + f[..., None] * (b - a)  # points on the near plane where edges cross it
    pts = np.concatenate([cam, cut], axis=2)  # (N, M, 20, 3)
    ok = np.concatenate([cam[..., 2] > NEAR, crosses], axis=2)
    z = np.maximum(pts[..., 2], NEAR)
    fx, fy = intrinsics[:, 0, 0, None, None], intrinsics[:, 1, 1, None, None]
    cx, cy = intrinsics[:, 0, 2, None, None], intrinsics[:, 1, 2, None, None]
    u = fx * pts[..., 0] / z + cx
    v = fy * pts[..., 1] / z + cy
    big = 1e9
    x0 = np.where(ok, u, big).min(-1)
    x1 = np.where(ok, u, -big).max(-1)
    y0 = np.where(ok, v, big).min(-1)
    y1 = np.where(ok, v, -big).max(-1)
    rect = np.stack([np.clip(x0, 0, w), np.clip(y0, 0, h), np.clip(x1, 0, w), np.clip(y1, 0, h)], -1)
    in_view = ok.any(-1) & (rect[..., 2] > rect[..., 0]) & (rect[..., 3] > rect[..., 1])
    return rect, in_view
