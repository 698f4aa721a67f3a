"""Rasterisation of footprints and polygons onto ego-centred grids, shared by every data source.

A cell is inside a shape when its centre is. Boxes are (x, y, length, width, yaw) in the planning
frame with yaw the heading of the length axis, counter-clockwise from +x (so a car driving forward,
along +y, has yaw = pi / 2).
"""

from __future__ import annotations

import numpy as np
import torch
from matplotlib.path import Path

from uad.geometry.grid import BevGrid


def rasterize_boxes(boxes: torch.Tensor, grid: BevGrid) -> torch.Tensor:
    """Occupancy of box footprints: boxes [M, 5] (x, y, l, w, yaw) -> bool [size, size] (row y, col x).

    Each box only tests the cells of its bounding window, so the cost is the boxes' area, not M x grid.
    """
    occ = torch.zeros(grid.size, grid.size, dtype=torch.bool)
    centers = grid.centers(torch.float64)
    for x, y, length, width, yaw in boxes.detach().to(torch.float64).cpu().tolist():
        reach = 0.5 * float(np.hypot(length, width))
        lo_j, hi_j = _window(x - reach, x + reach, grid)
        lo_i, hi_i = _window(y - reach, y + reach, grid)
        if lo_j >= hi_j or lo_i >= hi_i:
            continue
        cy, cx = torch.meshgrid(centers[lo_i:hi_i], centers[lo_j:hi_j], indexing="ij")
        dx, dy = cx - x, cy - y
        c, sn = np.cos(yaw), np.sin(yaw)
        along = dx * c + dy * sn  # coordinate along the box's length axis
        across = -dx * sn + dy * c
        inside = (along.abs() <= 0.5 * length + 1e-9) & (across.abs() <= 0.5 * width + 1e-9)
        occ[lo_i:hi_i, lo_j:hi_j] |= inside
    return occ


def _window(lo: float, hi: float, grid: BevGrid) -> tuple[int, int]:
    """Cell index range [a, b) whose centres can fall inside [lo, hi] along one axis."""
    a = int(np.floor((lo + grid.half_range) / grid.cell_size - 0.5))
    b = int(np.ceil((hi + grid.half_range) / grid.cell_size - 0.5)) + 1
    return max(a, 0), min(b, grid.size)


def rasterize_polygons(polygons: list, grid: BevGrid) -> torch.Tensor:
    """Union of filled polygons (each [P, 2] metres, x/y) -> bool [size, size] (row y, col x).

    Exact centre rule (matplotlib's point-in-path test), evaluated only inside each polygon's
    bounding window; image-drawing fills are off by a cell on some edges.
    """
    occ = np.zeros((grid.size, grid.size), dtype=bool)
    centers = grid.centers(torch.float64).numpy()
    for poly in polygons:
        pts = np.asarray(poly, dtype=np.float64)
        if len(pts) < 3:
            continue
        lo_j, hi_j = _window(pts[:, 0].min(), pts[:, 0].max(), grid)
        lo_i, hi_i = _window(pts[:, 1].min(), pts[:, 1].max(), grid)
        if lo_j >= hi_j or lo_i >= hi_i:
            continue
        cx, cy = np.meshgrid(centers[lo_j:hi_j], centers[lo_i:hi_i])
        inside = Path(pts).contains_points(np.stack([cx.ravel(), cy.ravel()], 1))
        occ[lo_i:hi_i, lo_j:hi_j] |= inside.reshape(cx.shape)
    return torch.from_numpy(occ)


def boundary_outline(filled: torch.Tensor) -> torch.Tensor:
    """1-cell-wide outline of a filled region: filled cells with a 4-neighbour outside the region.

    The grid's own border does not count as a boundary (the region may continue beyond it).
    """
    f = filled.bool()
    padded = torch.nn.functional.pad(f[None, None].float(), (1, 1, 1, 1), mode="replicate")[0, 0].bool()
    neighbours_in = padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
    return f & ~neighbours_in
