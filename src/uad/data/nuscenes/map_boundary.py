"""Road-boundary raster for the intersection metric (DESIGN.md §7, BEV-Planner protocol).

At index time the road_segment and lane polygons of each location are read once through the
devkit's `NuScenesMap` and stored as flat rings (global x/y); at training time the rings near the ego
are moved into the current planning frame, filled on the 0.1 m BevGrid(1000, 50.0) (their union, holes
cut per polygon) and outlined 1 px wide with the shared `boundary_outline`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from uad.data.batch import BOUNDARY_SIZE
from uad.data.poses import rigid_inverse
from uad.geometry import BevGrid, boundary_outline, rasterize_polygons

ROAD_LAYERS = ("road_segment", "lane")
BOUNDARY_GRID = BevGrid(BOUNDARY_SIZE, 50.0)


def extract_road_rings(root: Path, locations: list[str]) -> dict[str, np.ndarray]:
    """Rings of every road_segment / lane polygon of `locations` (index arrays, prefix `map_`)."""
    from nuscenes.map_expansion.map_api import NuScenesMap

    rings, polygon_ids, holes, ring_location = [], [], [], []
    polygon = 0
    for loc_id, location in enumerate(locations):
        nmap = NuScenesMap(dataroot=str(root), map_name=location)
        for layer in ROAD_LAYERS:
            for record in getattr(nmap, layer):
                shape = nmap.extract_polygon(record["polygon_token"])
                parts = [(np.asarray(shape.exterior.coords), False)]
                parts += [(np.asarray(hole.coords), True) for hole in shape.interiors]
                for xy, is_hole in parts:
                    if len(xy) >= 3:
                        rings.append(xy[:, :2].astype(np.float64))
                        polygon_ids.append(polygon)
                        holes.append(is_hole)
                        ring_location.append(loc_id)
                polygon += 1
    sizes = np.array([len(r) for r in rings], dtype=np.int64)
    xy = np.concatenate(rings) if rings else np.zeros((0, 2))
    bounds = np.array([[*r.min(0), *r.max(0)] for r in rings]).reshape(-1, 4)
    return {
        "map_locations": np.array(locations, dtype=str),
        "map_ring_start": np.concatenate([[0], np.cumsum(sizes)]),
        "map_ring_xy": xy,
        "map_ring_bounds": bounds,
        "map_ring_polygon": np.array(polygon_ids, dtype=np.int64),
        "map_ring_hole": np.array(holes, dtype=bool),
        "map_ring_location": np.array(ring_location, dtype=np.int64),
    }


class RoadBoundary:
    """Planning-frame boundary rasters from the stored rings; picklable, no devkit at run time."""

    def __init__(self, index: dict[str, np.ndarray], grid: BevGrid = BOUNDARY_GRID):
        self.grid = grid
        self.start = index["map_ring_start"]
        self.xy = index["map_ring_xy"]
        self.bounds = index["map_ring_bounds"]
        self.polygon = index["map_ring_polygon"]
        self.hole = index["map_ring_hole"]
        self.location = index["map_ring_location"]
        self.locations = [str(name) for name in index["map_locations"]]

    def __call__(self, location: str, lidar2global: np.ndarray) -> torch.Tensor:
        """bool [1000, 1000] (row y forward, column x right) around the LiDAR pose lidar2global [4, 4]."""
        if location not in self.locations:
            return torch.zeros(self.grid.size, self.grid.size, dtype=torch.bool)
        reach = self.grid.half_range * np.sqrt(2.0) + 1.0  # the grid's corners, whatever the heading
        cx, cy = lidar2global[0, 3], lidar2global[1, 3]
        near = (
            (self.location == self.locations.index(location))
            & (self.bounds[:, 0] <= cx + reach)
            & (self.bounds[:, 2] >= cx - reach)
            & (self.bounds[:, 1] <= cy + reach)
            & (self.bounds[:, 3] >= cy - reach)
        )
        global2plan = rigid_inverse(lidar2global)
        rings = {}
        for r in np.flatnonzero(near):
            xy = self.xy[self.start[r] : self.start[r + 1]]
            pts = np.c_[xy, np.zeros(len(xy)), np.ones(len(xy))] @ global2plan.T  # (P, 4)
            rings.setdefault(int(self.polygon[r]), []).append((pts[:, :2], bool(self.hole[r])))
        # polygons without holes fill together; a hole only cuts its own polygon, not the union
        plain = [parts[0][0] for parts in rings.values() if len(parts) == 1 and not parts[0][1]]
        filled = rasterize_polygons(plain, self.grid)
        for parts in rings.values():
            if len(parts) > 1 or parts[0][1]:
                outer = rasterize_polygons([p for p, h in parts if not h], self.grid)
                cut = rasterize_polygons([p for p, h in parts if h], self.grid)
                filled |= outer & ~cut
        return boundary_outline(filled)
