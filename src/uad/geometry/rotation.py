"""Rotation about the ego, counter-clockwise seen from above (DESIGN.md §2).

A point p maps to R(r) p; a rotated map satisfies F^r(p) = F(R(-r) p). Features, masks, trajectories
and the inverse rotation of the consistency loss all go through these two functions.
"""

from __future__ import annotations

import torch


def rotation_matrix(angle_rad: float | torch.Tensor, dtype=torch.float32) -> torch.Tensor:
    """2 x 2 counter-clockwise rotation matrix (batched when `angle_rad` is a tensor [...])."""
    a = torch.as_tensor(angle_rad, dtype=torch.float64)
    c, s = torch.cos(a), torch.sin(a)
    return torch.stack([torch.stack([c, -s], -1), torch.stack([s, c], -1)], -2).to(dtype)


def rotate_points(points: torch.Tensor, angle_rad: float) -> torch.Tensor:
    """Rotate points [..., 2] (x, y) counter-clockwise by `angle_rad` about the origin."""
    rot = rotation_matrix(angle_rad, dtype=points.dtype).to(points.device)
    return points @ rot.T


def rotation_quarter_turns(angle_deg: float) -> int:
    """Number of counter-clockwise quarter turns of an angle in degrees; it must be a multiple of 90."""
    turns = angle_deg / 90.0
    if abs(turns - round(turns)) > 1e-9:
        raise ValueError(
            f"BEV rotations must be multiples of 90 degrees (exact cell permutations), got {angle_deg}"
        )
    return int(round(turns)) % 4


def rotate_bev(bev: torch.Tensor, angle_deg: float) -> torch.Tensor:
    """Rotate square BEV maps [..., H (y), W (x)] counter-clockwise by a multiple of 90 degrees.

    F^r[i, j] = F(R(-r) p_ij); for r = 90 degrees that is F[W-1-j, i], which is torch.rot90 with
    k = -1 on (row, column) because row index grows with y (upwards), not downwards as in an image.
    """
    if bev.shape[-1] != bev.shape[-2]:
        raise ValueError(f"BEV maps must be square to rotate exactly, got {tuple(bev.shape[-2:])}")
    k = rotation_quarter_turns(angle_deg)
    return torch.rot90(bev, k=-k, dims=(-2, -1)) if k else bev
