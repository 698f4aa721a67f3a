"""Label quality: how well the angular labels Y_obj match the sectors that hold a visible object.

A GT-positive sector is one that a visible GT object inside the BEV range reaches: the object's
footprint (a 5 x 5 lattice of points over its l x w rectangle, yawed) lands in that sector. "Visible"
means one of the object's GT 2D boxes (matched by instance id) has visible fraction > `min_visible`.
Sectors without any BEV cell centre can never be labelled and are left out of both counts.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from uad.geometry import SectorPartition, sector_of_points


def footprint_points(boxes: torch.Tensor, steps: int = 5) -> torch.Tensor:
    """Points [M, steps*steps, 2] spread over each box footprint; boxes [M, 7] x y z l w h yaw."""
    t = torch.linspace(-0.5, 0.5, steps, dtype=boxes.dtype)
    u, v = torch.meshgrid(t, t, indexing="ij")
    local = torch.stack([u.flatten(), v.flatten()], -1)  # (S, 2) in units of (l, w)
    along = local[None] * boxes[:, None, 3:5]  # (M, S, 2)
    c, s = torch.cos(boxes[:, 6])[:, None], torch.sin(boxes[:, 6])[:, None]
    x = boxes[:, None, 0] + c * along[..., 0] - s * along[..., 1]
    y = boxes[:, None, 1] + s * along[..., 0] + c * along[..., 1]
    return torch.stack([x, y], -1)


def gt_sectors(sample: dict, partition: SectorPartition, min_visible: float = 0.0) -> torch.Tensor:
    """bool [K]: sectors reached by a visible GT object whose centre lies inside the BEV range."""
    boxes3d = sample["gt_boxes_3d"]["boxes"].double()
    inst3d = sample["gt_boxes_3d"]["instance"]
    seen = sample["gt_boxes_2d"]["instance"][sample["gt_boxes_2d"]["visible"] > min_visible]
    r = partition.grid.half_range
    keep = torch.isin(inst3d, seen) & (boxes3d[:, 0].abs() < r) & (boxes3d[:, 1].abs() < r)
    out = torch.zeros(partition.num_sectors, dtype=torch.bool)
    if keep.any():
        out[sector_of_points(footprint_points(boxes3d[keep]), partition.theta_deg).flatten()] = True
    return out & (partition.counts > 0)


@dataclass
class SectorCounts:
    """Accumulated sector true/false positives and misses, with a +-1 sector tolerance for precision."""

    tp: int = 0
    fp: int = 0
    fn: int = 0
    fp_tol: int = 0  # predicted sectors with no GT-positive sector within one sector either side

    def add(self, predicted: torch.Tensor, target: torch.Tensor) -> None:
        predicted, target = predicted.bool(), target.bool()
        near = target | target.roll(1) | target.roll(-1)
        self.tp += int((predicted & target).sum())
        self.fp += int((predicted & ~target).sum())
        self.fn += int((~predicted & target).sum())
        self.fp_tol += int((predicted & ~near).sum())

    @property
    def recall(self) -> float:
        return self.tp / max(self.tp + self.fn, 1)

    @property
    def precision(self) -> float:
        return self.tp / max(self.tp + self.fp, 1)

    @property
    def precision_tolerant(self) -> float:
        positives = self.tp + self.fp
        return (positives - self.fp_tol) / max(positives, 1)
