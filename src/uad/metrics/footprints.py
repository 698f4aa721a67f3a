"""Ego-footprint cell tests of the reference planning metrics, vectorised over batch, steps and cells.

Both references rasterise the ego rectangle once at the origin (the cells whose *centres* lie inside it,
what `skimage.draw.polygon` returns), shift those integer cells by `waypoint / cell_size`, truncate the
sum toward zero (numpy `astype(int32)`) and clip it to the grid, so a footprint that leaves the grid
piles onto the border cells instead of being dropped. Index arithmetic runs in float32 like the
references (their trajectories and `bx`/`dx` are float32 tensors), the sum with the integer cells in
float64 like numpy's promotion.

* UniAD `PlanningMetric.evaluate_single_coll` (also VAD/ST-P3): 0.5 m grid, no yaw, +0.5 m forward.
  Its two x-flips cancel, so it works directly in our planning frame (x right -> column, y -> row).
* BEV-Planner `metric_stp3.PlanningMetric.evaluate_single_coll`: 0.1 m grid, box 0.5 + 0.985793 m
  ahead, yawed. It works in the ego frame (f forward, l left) with `seg[t, l_index, f_index]`; we map
  our planning frame (x right, y forward) onto it exactly: f = y, l = -x, and its cell (l, f) is our
  cell (row f, column size-1-l) -- the same physical cell, so the reference's floors land identically.
"""

from __future__ import annotations

import torch

from uad.geometry.grid import BevGrid, metric_grid

EGO_LENGTH = 4.084  # m, UniAD/VAD/BEV-Planner ego box
EGO_WIDTH = 1.85
UNIAD_OFFSET = 0.5  # m forward of the waypoint ("follow uniad, add a 0.5m offset")
LIDAR_TO_EGO = 0.985793  # m, nuScenes LiDAR ahead of the ego (IMU) origin, added by BEV-Planner
BEVPLANNER_OFFSET = UNIAD_OFFSET + LIDAR_TO_EGO
BEVPLANNER_GRID = BevGrid(size=1000, half_range=50.0)
YAW_MIN_STEP = 1.0  # m: BEV-Planner keeps yaw 0 for a step shorter than this


def footprint_cells(grid: BevGrid, offset: float) -> torch.Tensor:
    """Absolute (forward_index, lateral_index) of the cells whose centres lie in the ego box at the origin.

    The box spans [offset - L/2, offset + L/2] forward and [-W/2, W/2] sideways -> long [K, 2].
    The lateral set is symmetric about the origin, so it is the same for x-right and y-left axes.
    """
    c = grid.centers(torch.float64)
    fwd = torch.nonzero((c - offset).abs() <= EGO_LENGTH / 2).flatten()
    lat = torch.nonzero(c.abs() <= EGO_WIDTH / 2).flatten()
    f, l = torch.meshgrid(fwd, lat, indexing="ij")
    return torch.stack([f.flatten(), l.flatten()], dim=-1)


def _shift(cells: torch.Tensor, coord: torch.Tensor, cell_size: float, size: int) -> torch.Tensor:
    """trunc(cells + coord / cell_size) clipped to the grid: cells [..., K] (float64), coord [B, T]."""
    step = (coord.float() / torch.tensor(cell_size, dtype=torch.float32)).double()
    return torch.trunc(cells + step[..., None]).long().clamp(0, size - 1)


def lookup(grid_map: torch.Tensor, rows: torch.Tensor, cols: torch.Tensor) -> torch.Tensor:
    """Any occupied cell per step: map [B, T, H, W] (per step) or [B, H, W] (static), rows/cols [B, T, K]."""
    b, t, k = rows.shape
    width = grid_map.shape[-1]
    index = rows * width + cols  # (B, T, K)
    if grid_map.dim() == 3:
        flat = grid_map.reshape(b, -1)
        return torch.gather(flat, 1, index.reshape(b, t * k)).reshape(b, t, k).any(-1)
    flat = grid_map.reshape(b, t, -1)
    return torch.gather(flat, 2, index).any(-1)


def uniad_box_cells(traj: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Rows and columns [B, T, K] of the UniAD footprint (32 cells) at every waypoint of traj [B, T, 2]."""
    grid = metric_grid()
    cells = footprint_cells(grid, UNIAD_OFFSET).to(traj.device, torch.float64)  # (K, 2) row, col
    rows = _shift(cells[:, 0], traj[..., 1], grid.cell_size, grid.size)
    cols = _shift(cells[:, 1], traj[..., 0], grid.cell_size, grid.size)
    return rows, cols


def uniad_point_cell(traj: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """UniAD's waypoint cell: ((p - bx) / dx).long() with bx = -49.75, dx = 0.5 (float32); no clipping."""
    grid = metric_grid()
    bx = torch.tensor(-grid.half_range + grid.cell_size / 2, dtype=torch.float32)
    dx = torch.tensor(grid.cell_size, dtype=torch.float32)
    col = ((traj[..., 0].float() - bx) / dx).long()
    row = ((traj[..., 1].float() - bx) / dx).long()
    inside = (row >= 0) & (row < grid.size) & (col >= 0) & (col < grid.size)
    return row.clamp(0, grid.size - 1), col.clamp(0, grid.size - 1), inside


def bevplanner_yaw(traj: torch.Tensor) -> torch.Tensor:
    """Heading per step in BEV-Planner's ego frame (0 = forward, CCW towards the left), [B, T].

    Direction from the previous waypoint (the origin before step 0); 0 when that step is < 1 m.
    """
    prev = torch.cat([torch.zeros_like(traj[:, :1]), traj[:, :-1]], dim=1)
    delta = (traj - prev).float()  # (B, T, 2) as x right, y forward
    d_fwd, d_left = delta[..., 1], -delta[..., 0]
    yaw = torch.atan2(d_left, d_fwd)
    return torch.where(delta.norm(dim=-1) < YAW_MIN_STEP, torch.zeros_like(yaw), yaw)


def bevplanner_box_cells(traj: torch.Tensor, size: int) -> tuple[torch.Tensor, torch.Tensor]:
    """Rows and columns [B, T, K] *in our layout* of the yawed BEV-Planner box on a grid of `size` cells.

    The footprint is computed on the 0.1 m grid; for a coarser map (size dividing 1000) the fine cells
    are mapped to the coarse cell containing them, i.e. a lookup in its nearest-neighbour upsampling.
    """
    grid = BEVPLANNER_GRID
    if grid.size % size:
        raise ValueError(f"BEV-Planner maps must have a size dividing {grid.size}, got {size}")
    centre = (grid.size - 1) / 2  # 499.5: index of the origin in cell units
    cells = footprint_cells(grid, BEVPLANNER_OFFSET).to(traj.device, torch.float64) - centre  # (K, 2) f, l
    yaw = bevplanner_yaw(traj)
    cos, sin = yaw.cos().double()[..., None], yaw.sin().double()[..., None]  # (B, T, 1)
    f_rot = torch.round(cells[:, 0] * cos - cells[:, 1] * sin + centre)  # (B, T, K), half to even like np
    l_rot = torch.round(cells[:, 0] * sin + cells[:, 1] * cos + centre)
    f_idx = _shift(f_rot, traj[..., 1], grid.cell_size, grid.size)
    l_idx = _shift(l_rot, -traj[..., 0], grid.cell_size, grid.size)
    factor = grid.size // size
    return f_idx // factor, (grid.size - 1 - l_idx) // factor


def bevplanner_point_cell(traj: torch.Tensor, size: int) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """BEV-Planner's waypoint cell ((p - bx) / dx).long() on the 0.1 m grid, in our layout; no clipping."""
    grid = BEVPLANNER_GRID
    bx = torch.tensor(-grid.half_range + grid.cell_size / 2, dtype=torch.float32)
    dx = torch.tensor(grid.cell_size, dtype=torch.float32)
    f_idx = ((traj[..., 1].float() - bx) / dx).long()
    l_idx = ((-traj[..., 0].float() - bx) / dx).long()
    inside = (f_idx >= 0) & (f_idx < grid.size) & (l_idx >= 0) & (l_idx < grid.size)
    factor = grid.size // size
    row = f_idx.clamp(0, grid.size - 1) // factor
    col = (grid.size - 1 - l_idx.clamp(0, grid.size - 1)) // factor
    return row, col, inside
