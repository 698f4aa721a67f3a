"""Where objects stand on the road ahead, from F_b: a label-free BEV head and the stop it drives.

The angular pretext asks F_b which direction holds an object, never how far. `GroundContactHead`
asks F_b where the objects' near edges touch the ground, the label of `uad.labels.ground_contact`
(2D ROIs + calibration + flat ground, no 3D annotation). `stop_before_contact` is what driving does
with it: walk the plan from the ego, read the contact probability of the cells in a corridor of the
car's width around it, and end the plan `margin` metres before the first point over `threshold`. The
plan head is left as it is; the stop reads the cameras directly, as a safety controller reads an
object map.
Both are off unless `model.ground_contact.enabled` (and `stop_threshold` for the stop).
"""

from __future__ import annotations

import torch
from torch import nn
from torch.nn import functional as F

from uad.classes import GROUPS
from uad.geometry import BevGrid, point_to_cell
from uad.labels.ground_contact import ground_contact_mask
from uad.model.config import GroundContactConfig

PRIOR_PROBABILITY = 0.01  # a contact cell's prior (the label lights well under 1 % of the fine cells)


class GroundContactHead(nn.Module):
    """Contact logits per ROI group (`uad.classes.GROUPS`) on a grid `upsample` times finer than F_b:
    a 2 m cell holds a lane, and the stop must tell a car parked at the kerb from one in the lane."""

    def __init__(self, cfg: GroundContactConfig, channels: int, grid: BevGrid):
        super().__init__()
        self.cfg, self.upsample = cfg, cfg.upsample
        self.grid = BevGrid(grid.size * cfg.upsample, grid.half_range)  # the contact map's grid
        outputs = len(GROUPS) * cfg.upsample**2
        self.net = nn.Sequential(
            nn.Conv2d(channels, channels, 3, padding=1),
            nn.ReLU(inplace=True),
            nn.Conv2d(channels, outputs, 1),
        )
        nn.init.constant_(self.net[-1].bias, float(torch.logit(torch.tensor(PRIOR_PROBABILITY))))

    def forward(self, bev: torch.Tensor) -> torch.Tensor:
        """F_b [B, C, Hb, Wb] -> contact logits [B, G, Hb*u, Wb*u] (u = `upsample`)."""
        return F.pixel_shuffle(self.net(bev), self.upsample)

    def targets(self, rois: list[dict], lidar2img: torch.Tensor) -> torch.Tensor:
        """float [B, G, Hb*u, Wb*u] contact labels from each sample's ROIs (their `label` is the group)
        and its current frame's lidar2img [B, Q, N, 4, 4]."""
        z, groups = self.cfg.ground_z, len(GROUPS)
        return torch.stack(
            [
                ground_contact_mask(
                    r["boxes"], r["cam"], l2i[-1], self.grid, z, label=r["label"], groups=groups
                )
                for r, l2i in zip(rois, lidar2img)
            ]
        ).float()

    def loss(self, logits: torch.Tensor, rois: list[dict], lidar2img: torch.Tensor) -> torch.Tensor:
        """BCE over every cell and group, contact cells weighted `pos_weight` (they are rare)."""
        target = self.targets(rois, lidar2img.to(logits.device)).to(logits.dtype)
        weight = torch.as_tensor(self.cfg.pos_weight, dtype=logits.dtype, device=logits.device)
        return F.binary_cross_entropy_with_logits(logits, target, pos_weight=weight)

    def stop_map(self, logits: torch.Tensor) -> torch.Tensor:
        """[B, Hb*u, Wb*u]: the contact probability of the groups the stop heeds (`stop_groups`)."""
        index = [GROUPS.index(g) for g in self.cfg.stop_groups]
        return torch.sigmoid(logits[:, index]).amax(1)


CORRIDOR_POINTS = 5  # read across the corridor at each step of the path, its two edges included


def stop_before_contact(
    traj: torch.Tensor,
    contact: torch.Tensor,
    grid: BevGrid,
    threshold: float,
    half_width: float,
    margin: float,
    step: float = 0.5,
) -> tuple[torch.Tensor, torch.Tensor]:
    """Plans [B, T, 2] (metres, planning frame, from the ego at the origin) cut `margin` metres before
    the first point of their path where the contact probability `contact` [B, Hb, Wb] in a corridor of
    `half_width` metres either side exceeds `threshold`; waypoints past the cut collapse onto it, so the
    controller slows and stops there. Returns the plans and the free distance along each path [B]
    (inf where nothing is over the threshold)."""
    b, t, _ = traj.shape
    path = torch.cat([traj.new_zeros(b, 1, 2), traj], 1)  # (B, T+1, 2) from the ego
    seg = path[:, 1:] - path[:, :-1]  # (B, T, 2)
    seg_len = seg.norm(dim=-1)  # (B, T)
    arc = torch.cat([traj.new_zeros(b, 1), seg_len.cumsum(1)], 1)  # (B, T+1) arc length at each waypoint
    total = float(arc[:, -1].max())
    s = torch.arange(0.0, total + step, step, dtype=traj.dtype, device=traj.device)  # (S,)
    points, normal = _along(path, arc, s)  # (B, S, 2) each
    offsets = torch.linspace(-half_width, half_width, CORRIDOR_POINTS, dtype=traj.dtype, device=traj.device)
    corridor = points[:, :, None] + offsets[None, None, :, None] * normal[:, :, None]  # (B, S, L, 2)
    prob = cell_values(contact, corridor.flatten(1, 2), grid)  # (B, S*L)
    hit = (prob.view(b, len(s), CORRIDOR_POINTS).amax(-1) > threshold) & (s[None] <= arc[:, -1:])  # (B, S)
    first = torch.where(hit.any(1), s[hit.float().argmax(1)], torch.full_like(arc[:, 0], float("inf")))
    stop_at = (first - margin).clamp(min=0.0)  # (B,) arc length the plan may reach
    keep = torch.minimum(arc[:, 1:], stop_at[:, None])  # (B, T) each waypoint's arc length after the cut
    cut, _ = _along(path, arc, keep)
    return torch.where((arc[:, 1:] > stop_at[:, None])[..., None], cut, traj), first


def cell_values(maps: torch.Tensor, xy: torch.Tensor, grid: BevGrid) -> torch.Tensor:
    """The value of the cell each point [B, P, 2] (metres) falls in, of maps [B, H, W] -> [B, P]; 0 off
    the grid. A cell, not a bilinear blend: one object's cell reads whole from anywhere inside it."""
    row, col, inside = point_to_cell(xy, grid)
    flat = (row.clamp(0, grid.size - 1) * grid.size + col.clamp(0, grid.size - 1)).flatten(1)  # (B, P)
    return maps.flatten(1).gather(1, flat).view(row.shape) * inside


def _along(path: torch.Tensor, arc: torch.Tensor, s: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Points and unit left normals of polylines path [B, P, 2] (arc lengths arc [B, P]) at arc lengths
    s [S] or [B, S], clamped to each polyline's ends -> [B, S, 2] each."""
    b = path.shape[0]
    s = s.expand(b, -1) if s.dim() == 1 else s
    index = torch.searchsorted(arc.contiguous(), s.contiguous(), right=True).clamp(1, path.shape[1] - 1) - 1
    start = path.gather(1, index[..., None].expand(-1, -1, 2))  # (B, S, 2)
    end = path.gather(1, (index + 1)[..., None].expand(-1, -1, 2))
    a0, a1 = arc.gather(1, index), arc.gather(1, index + 1)
    frac = ((s - a0) / (a1 - a0).clamp(min=1e-6)).clamp(0.0, 1.0)[..., None]
    direction = end - start
    unit = direction / direction.norm(dim=-1, keepdim=True).clamp(min=1e-6)
    # a zero-length segment (a plan standing still) reads straight ahead (+y, the planning frame's forward)
    still = direction.norm(dim=-1, keepdim=True) < 1e-6
    unit = torch.where(still, torch.tensor([0.0, 1.0], dtype=path.dtype, device=path.device), unit)
    normal = torch.stack([-unit[..., 1], unit[..., 0]], -1)
    return start + frac * direction, normal
