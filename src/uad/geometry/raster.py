"""Rasterisation of footprints and polygons onto ego-centred grids, shared by every data source.

A cell is inside a shape when its centre is. Boxes are (x, y, length, width, yaw) in the planning
frame with yaw the heading of the length axis, counter-clockwise from +x (so a car driving forward,
along +y, has yaw = pi / 2).
"""

from __future__ import annotations

import numpy as np
import torch
from PIL import Image, ImageDraw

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
    """Union of filled polygons (each [P, 2] metres, x/y) -> bool [size, size] (row y, col x)."""
    image = Image.new("1", (grid.size, grid.size), 0)
    draw = ImageDraw.Draw(image)
    for poly in polygons:
        pts = np.asarray(poly, dtype=np.float64)
        if len(pts) < 3:
            continue
        # pixel u = column (x), v = row (y); cell centre j sits at u = j
        uv = (pts + grid.half_range) / grid.cell_size - 0.5
        draw.polygon([tuple(p) for p in uv.tolist()], fill=1)
    return torch.from_numpy(np.array(image, dtype=bool))


def boundary_outline(filled: torch.Tensor) -> torch.Tensor:
    """1-cell-wide outline of a filled region: filled cells with a 4-neighbour outside the region.

    The grid's own border does not count as a boundary (the region may continue beyond it).
    """
    f = filled.bool()
    padded = torch.nn.functional.pad(f[None, None].float(), (1, 1, 1, 1), mode="replicate")[0, 0].bool()
    neighbours_in = padded[:-2, 1:-1] & padded[2:, 1:-1] & padded[1:-1, :-2] & padded[1:-1, 2:]
    return f & ~neighbours_in
