"""Evaluation rasters the data sources build for the planning metrics (shared by both sources).

* `occupancy_from_boxes`: per future step, the footprints (with yaw) of the GT boxes of the metric
  classes -> bool [T, 200, 200] on the metric grid (`batch["occupancy"]`), or on any grid.
  UniAD counts vehicles only (its occupancy GT), VAD/ST-P3 vehicles + pedestrians: `classes` selects.
* `boundary_from_polygons`: the road-boundary raster of the intersection metric: union of road and
  lane polygons, its outline 1 cell wide, on the 1000 x 1000 / 0.1 m grid (`batch["drivable_boundary"]`).
* The BEV-Planner collision needs occupancy at 0.1 m. BEV-Planner itself rasterises the future boxes
  at 0.1 m (`cv2.fillPoly`); a source that can afford [T, 1000, 1000] per sample passes
  `occupancy_from_boxes(..., grid=FINE_GRID)` as `batch["occupancy_fine"]`. Without it the metric
  reads the 0.5 m `occupancy` as its nearest-neighbour upsampling (`upsample_occupancy`), exact for
  cell-aligned shapes, otherwise box edges move by up to 0.25 m (documented in docs/metrics.md).
"""

from __future__ import annotations

import torch

from uad.classes import CLASSES, metric_class_mask
from uad.geometry.grid import BevGrid, metric_grid
from uad.geometry.raster import boundary_outline, rasterize_boxes, rasterize_polygons

FINE_GRID = BevGrid(size=1000, half_range=50.0)


def occupancy_from_boxes(
    boxes_per_step: list, labels_per_step: list, classes: str = "vehicle", grid: BevGrid | None = None
) -> torch.Tensor:
    """bool [T, size, size]: footprints of the boxes of class selection `classes` at each step.

    boxes_per_step: T tensors [M_t, 7] (x, y, z, l, w, h, yaw) or [M_t, 5] (x, y, l, w, yaw) in the
    current planning frame; labels_per_step: T long tensors [M_t] of fine class indices into CLASSES.
    A missing step (None) is empty.
    """
    grid = grid or metric_grid()
    if len(boxes_per_step) != len(labels_per_step):
        raise ValueError(
            f"occupancy_from_boxes: {len(boxes_per_step)} box steps but {len(labels_per_step)} label steps"
        )
    keep_class = torch.tensor(metric_class_mask(classes))
    out = torch.zeros(len(boxes_per_step), grid.size, grid.size, dtype=torch.bool)
    for t, (boxes, labels) in enumerate(zip(boxes_per_step, labels_per_step)):
        if boxes is None or len(boxes) == 0:
            continue
        labels = torch.as_tensor(labels, dtype=torch.long)
        if labels.shape[0] != boxes.shape[0] or labels.min() < 0 or labels.max() >= len(CLASSES):
            raise ValueError(
                f"occupancy_from_boxes: step {t} has {boxes.shape[0]} boxes and labels "
                f"{labels.tolist()}; labels must index CLASSES (0..{len(CLASSES) - 1})"
            )
        out[t] = rasterize_boxes(_footprints(boxes)[keep_class[labels]], grid)
    return out


def _footprints(boxes: torch.Tensor) -> torch.Tensor:
    """(x, y, l, w, yaw) [M, 5] from 7-dof (x, y, z, l, w, h, yaw) or already 5-dof boxes."""
    if boxes.dim() != 2 or boxes.shape[1] not in (5, 7):
        raise ValueError(
            f"boxes must be [M, 7] (x,y,z,l,w,h,yaw) or [M, 5] (x,y,l,w,yaw), got {tuple(boxes.shape)}"
        )
    return boxes[:, [0, 1, 3, 4, 6]] if boxes.shape[1] == 7 else boxes


def boundary_from_polygons(polygons: list, grid: BevGrid | None = None) -> torch.Tensor:
    """Road-boundary raster bool [size, size]: outline of the union of the road and lane polygons."""
    return boundary_outline(rasterize_polygons(polygons, grid or FINE_GRID))


def upsample_occupancy(occupancy: torch.Tensor, size: int = FINE_GRID.size) -> torch.Tensor:
    """Nearest-neighbour upsampling [..., H, H] -> [..., size, size] (size a multiple of H).

    The 0.5 m metric grid and the 0.1 m grid cover the same square, so each coarse cell becomes an
    exact 5 x 5 block. The BEV-Planner metric reads the coarse map this way without materialising it.
    """
    h = occupancy.shape[-1]
    if size % h:
        raise ValueError(f"cannot upsample a {h}-cell map to {size} cells (not a multiple)")
    f = size // h
    return occupancy.repeat_interleave(f, dim=-2).repeat_interleave(f, dim=-1)
