"""Square ego-centred grids: the BEV feature grid, the 0.5 m metric grid, the 0.1 m BEV-Planner grid.

Cell (i, j) has centre x_j = -R + (j + 1/2) s, y_i = -R + (i + 1/2) s with s = 2R / size:
row index = y (forward), column index = x (right). Because the grid is square and centred on the ego,
a rotation by a multiple of 90 degrees is an exact permutation of its cells.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass(frozen=True)
class BevGrid:
    """A square grid of `size` x `size` cells covering [-half_range, half_range]^2 metres."""

    size: int
    half_range: float

    def __post_init__(self):
        if int(self.size) != self.size or self.size <= 0:
            raise ValueError(f"BEV grid size must be a positive integer, got {self.size!r}")
        if not self.half_range > 0:
            raise ValueError(f"BEV grid half_range must be > 0 metres, got {self.half_range!r}")

    @property
    def cell_size(self) -> float:
        return 2.0 * self.half_range / self.size

    def centers(self, dtype=torch.float32) -> torch.Tensor:
        """Cell-centre coordinates along one axis, [size] (the same for x and y)."""
        return cell_centers(self.size, self.half_range, dtype)

    def cell_xy(self, dtype=torch.float32) -> torch.Tensor:
        """Centre of every cell, [size, size, 2] as (x, y), indexed [i (y), j (x)]."""
        c = self.centers(dtype)
        y, x = torch.meshgrid(c, c, indexing="ij")
        return torch.stack([x, y], dim=-1)


def cell_centers(size: int, half_range: float, dtype=torch.float32) -> torch.Tensor:
    """Cell-centre coordinates of a `size`-cell axis over [-half_range, half_range], [size]."""
    s = 2.0 * half_range / size
    return (-half_range + (torch.arange(size, dtype=torch.float64) + 0.5) * s).to(dtype)


def point_to_cell(xy: torch.Tensor, grid: BevGrid) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Row, column and in-grid flag of points [..., 2] (floor of the position in cell units)."""
    col = torch.floor((xy[..., 0] + grid.half_range) / grid.cell_size).long()
    row = torch.floor((xy[..., 1] + grid.half_range) / grid.cell_size).long()
    inside = (row >= 0) & (row < grid.size) & (col >= 0) & (col < grid.size)
    return row, col, inside


def features_at_points(features: torch.Tensor, xy: torch.Tensor, grid: BevGrid) -> torch.Tensor:
    """Bilinear read of F_b [B, C, H, W] at points [B, P, 2] metres (x, y) -> [B, P, C]; zero off the grid."""
    # (B, 1, P, 2) in [-1, 1]: x indexes columns, y rows
    norm = (xy / grid.half_range).to(features.dtype)[:, None]
    read = torch.nn.functional.grid_sample(features, norm, align_corners=False, padding_mode="zeros")
    return read[:, :, 0].transpose(1, 2)  # (B, P, C)


def metric_grid() -> BevGrid:
    """The collision grid of UniAD/VAD: 200 x 200 cells of 0.5 m over [-50, 50]^2."""
    return BevGrid(size=200, half_range=50.0)
