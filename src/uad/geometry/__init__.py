"""Frames, grids, rotations and sectors: the conventions of DESIGN.md §2, one function per kind.

Planning frame: x right, y forward, z up, origin at the (current) LiDAR. Every other module imports
these helpers instead of re-deriving a convention.
"""

from uad.geometry.driving import (
    COMMAND_NAMES,
    LEFT,
    RIGHT,
    STRAIGHT,
    command_from_trajectory,
    direction_labels,
)
from uad.geometry.grid import BevGrid, cell_centers, features_at_points, metric_grid, point_to_cell
from uad.geometry.raster import boundary_outline, rasterize_boxes, rasterize_polygons
from uad.geometry.rotation import rotate_bev, rotate_points, rotation_matrix, rotation_quarter_turns
from uad.geometry.sectors import SectorPartition, angular_labels, num_sectors, sector_of_points

__all__ = [
    "COMMAND_NAMES",
    "LEFT",
    "RIGHT",
    "STRAIGHT",
    "BevGrid",
    "SectorPartition",
    "angular_labels",
    "boundary_outline",
    "cell_centers",
    "command_from_trajectory",
    "direction_labels",
    "features_at_points",
    "metric_grid",
    "num_sectors",
    "point_to_cell",
    "rasterize_boxes",
    "rasterize_polygons",
    "rotate_bev",
    "rotate_points",
    "rotation_matrix",
    "rotation_quarter_turns",
    "sector_of_points",
]
