"""Label quality: how well the angular labels Y_obj match the sectors that hold a visible object.

A GT-positive sector is one that a visible GT object inside the BEV range reaches: the object's
footprint (a 5 x 5 lattice of points over its l x w rectangle, yawed) lands in that sector. "Visible"
means one of the object's GT 2D boxes (matched by instance id) has visible fraction > `min_visible`.
Sectors without any BEV cell centre can never be labelled and are left out of both counts.

`miss_causes` says why labels miss a GT-positive sector, which even perfect 2D boxes (`gt2d`) do: the
sector's objects reach it only beyond the grid or where no camera sees them, or M's cells (one pillar
per cell centre) are too coarse for where the object reaches the sector, or its pillar heights step
over the object.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch

from uad.geometry import BevGrid, SectorPartition, sector_of_points
from uad.labels.angular import sector_labels
from uad.labels.bev_mask import MIN_DEPTH, bev_object_mask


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


def visible_boxes(sample: dict, half_range: float, min_visible: float = 0.0) -> torch.Tensor:
    """GT 3D boxes [M, 7] (float64) of the visible objects whose centre lies inside the BEV range."""
    boxes3d = sample["gt_boxes_3d"]["boxes"].double()
    seen = sample["gt_boxes_2d"]["instance"][sample["gt_boxes_2d"]["visible"] > min_visible]
    inside = (boxes3d[:, 0].abs() < half_range) & (boxes3d[:, 1].abs() < half_range)
    return boxes3d[torch.isin(sample["gt_boxes_3d"]["instance"], seen) & inside]


def gt_sectors(sample: dict, partition: SectorPartition, min_visible: float = 0.0) -> torch.Tensor:
    """bool [K]: sectors reached by a visible GT object whose centre lies inside the BEV range."""
    boxes = visible_boxes(sample, partition.grid.half_range, min_visible)
    out = torch.zeros(partition.num_sectors, dtype=torch.bool)
    if len(boxes):
        out[sector_of_points(footprint_points(boxes), partition.theta_deg).flatten()] = True
    return out & (partition.counts > 0)


MISS_CAUSES = (
    "outside the BEV range",
    "outside every camera",
    "between cell centres",
    "between pillar heights",
    "other",
)


def miss_causes(
    sample: dict,
    rois: dict,
    partition: SectorPartition,
    pillar_heights,
    predicted: torch.Tensor,
    target: torch.Tensor,
    min_visible: float = 0.0,
    refine: int = 16,
) -> dict[str, int]:
    """Each missed GT-positive sector (`target & ~predicted`, [K]) counted under the first cause that
    explains it (MISS_CAUSES): its objects reach it only beyond the BEV grid's edge; no camera image
    holds their part inside it; the labels from the same `rois` on a `refine` x finer grid have it;
    they have it on that grid with pillar points every 0.25 m from the objects' bottoms to the highest
    pillar; else "other". "next to a label" counts the misses whose neighbour sector is labelled."""
    missed = torch.nonzero(target & ~predicted).flatten().tolist()
    out = dict.fromkeys((*MISS_CAUSES, "next to a label"), 0)
    if not missed:
        return out
    lidar2img, (height, width) = sample["lidar2img"][-1].double(), sample["meta"]["image_size"]
    r = partition.grid.half_range
    boxes = visible_boxes(sample, r, min_visible)
    points = footprint_points(boxes)  # (M, 25, 2)
    sectors = sector_of_points(points, partition.theta_deg)  # (M, 25)
    on_grid = (points.abs() < r).all(-1)  # (M, 25)
    finer = BevGrid(partition.grid.size * refine, r)

    def labels(heights) -> torch.Tensor:
        mask = bev_object_mask(rois["boxes"], rois["cam"], lidar2img.float(), finer, heights)
        return sector_labels(mask, SectorPartition(finer, partition.theta_deg)) > 0

    bottom = float((boxes[:, 2] - boxes[:, 5] / 2).min()) if len(boxes) else min(pillar_heights)
    fine = labels(pillar_heights)
    dense = labels(torch.arange(min(bottom, min(pillar_heights)), max(pillar_heights) + 1e-6, 0.25))
    for k in missed:
        if not (on_grid & (sectors == k)).any():
            cause = MISS_CAUSES[0]
        elif not _imaged(points, sectors == k, boxes, lidar2img, height, width):
            cause = MISS_CAUSES[1]
        else:
            cause = MISS_CAUSES[2] if fine[k] else MISS_CAUSES[3] if dense[k] else MISS_CAUSES[4]
        out[cause] += 1
        out["next to a label"] += int(predicted[k - 1] or predicted[(k + 1) % len(predicted)])
    return out


def _imaged(points, in_sector, boxes, lidar2img, height: int, width: int) -> bool:
    """Whether any camera image holds a footprint point of `in_sector` [M, S] at any of 5 heights over
    its object's vertical extent."""
    for m in torch.nonzero(in_sector.any(1)).flatten().tolist():
        xy = points[m][in_sector[m]]  # (P, 2)
        for z in torch.linspace(
            float(boxes[m, 2] - boxes[m, 5] / 2), float(boxes[m, 2] + boxes[m, 5] / 2), 5
        ):
            homo = torch.cat([xy, torch.full_like(xy[:, :1], float(z)), torch.ones_like(xy[:, :1])], 1)
            cam = torch.einsum("cij,nj->cni", lidar2img, homo)  # (Ncam, P, 4)
            depth = cam[..., 2]
            u, v = (cam[..., :2] / depth.clamp(min=MIN_DEPTH)[..., None]).unbind(-1)
            if ((depth > MIN_DEPTH) & (u >= 0) & (u <= width) & (v >= 0) & (v <= height)).any():
                return True
    return False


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
