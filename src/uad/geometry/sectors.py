"""Angular sectors of the BEV plane: the partition shared by features (model) and labels (pretext).

Sector k spans [k theta, (k+1) theta) counter-clockwise from the +x (right) axis; a point's angle is
phi = atan2(y, x) mod 2 pi. The cell -> sector index is computed once per grid and reused, so that
the features the model gathers and the labels it is supervised with can never disagree.
"""

from __future__ import annotations

import torch

from uad.geometry.grid import BevGrid


def num_sectors(theta_deg: float) -> int:
    """K = 360 / theta; theta must divide 360 exactly."""
    if not theta_deg > 0:
        raise ValueError(f"partition angle theta must be > 0 degrees, got {theta_deg}")
    k = 360.0 / theta_deg
    if abs(k - round(k)) > 1e-9:
        raise ValueError(
            f"partition angle theta={theta_deg} degrees must divide 360 (K = 360/theta = {k:.4g})"
        )
    return int(round(k))


def sector_of_points(xy: torch.Tensor, theta_deg: float) -> torch.Tensor:
    """Sector index (long) of points [..., 2]; computed in float64 degrees so boundaries are stable."""
    k = num_sectors(theta_deg)
    xy = xy.to(torch.float64)
    phi = torch.rad2deg(torch.atan2(xy[..., 1], xy[..., 0])) % 360.0
    return torch.clamp(torch.floor(phi / theta_deg).long(), 0, k - 1)


def gather_cells(bev: torch.Tensor, index: torch.Tensor, valid: torch.Tensor) -> torch.Tensor:
    """BEV [B, C, H, W] -> tokens [B, K, N, C] with index/valid [K, N] (flat cell index), zero on padding."""
    b, c = bev.shape[:2]
    flat = bev.flatten(2).transpose(1, 2)  # (B, H*W, C)
    out = flat[:, index.flatten()].view(b, *index.shape, c)  # (B, K, N, C)
    return out * valid[None, :, :, None]


class SectorPartition:
    """Precomputed gather of a BEV grid into K sectors of at most N cells each.

    index: long [K, N]   flat cell index (i * W + j) of the n-th cell of sector k (0 where padded)
    valid: bool [K, N]   False on padding
    cell_sector: long [H * W]  sector of every cell
    Cells inside a sector are ordered by distance from the ego, so n grows outwards. On small grids
    with small theta some sectors hold no cell centre at all (their `valid` row is all False); the
    model treats them as empty observations and their label is always 0.
    """

    def __init__(self, grid: BevGrid, theta_deg: float):
        self.grid = grid
        self.theta_deg = float(theta_deg)
        self.num_sectors = num_sectors(theta_deg)
        xy = grid.cell_xy(torch.float64).reshape(-1, 2)  # (H*W, 2)
        self.cell_sector = sector_of_points(xy, theta_deg)  # (H*W,)
        radius = xy.norm(dim=-1)
        # stable sort by (sector, radius): one argsort over a combined key, no loop over sectors
        order = torch.argsort(self.cell_sector.double() * (4.0 * grid.half_range) + radius, stable=True)
        counts = torch.bincount(self.cell_sector, minlength=self.num_sectors)  # (K,)
        self.max_cells = int(counts.max())
        self.counts = counts
        starts = torch.cumsum(counts, 0) - counts  # (K,)
        slot = torch.arange(xy.shape[0]) - starts[self.cell_sector[order]]  # position inside its sector
        self.index = torch.zeros(self.num_sectors, self.max_cells, dtype=torch.long)
        self.valid = torch.zeros(self.num_sectors, self.max_cells, dtype=torch.bool)
        self.index[self.cell_sector[order], slot] = order
        self.valid[self.cell_sector[order], slot] = True

    def gather(self, bev: torch.Tensor) -> torch.Tensor:
        """BEV features [B, C, H, W] -> angular features [B, K, N, C], zero on padding."""
        return gather_cells(bev, self.index.to(bev.device), self.valid.to(bev.device))

    def scatter(self, angular: torch.Tensor) -> torch.Tensor:
        """Inverse of `gather`: angular features [B, K, N, C] -> BEV [B, C, H, W]."""
        b, _, _, c = angular.shape
        valid = self.valid.to(angular.device)
        cells = self.index.to(angular.device)[valid]  # (H*W,)
        flat = angular.new_zeros(b, self.grid.size * self.grid.size, c)
        flat[:, cells] = angular[:, valid]
        return flat.transpose(1, 2).reshape(b, c, self.grid.size, self.grid.size)

    def to(self, device) -> SectorPartition:
        self.index, self.valid, self.cell_sector = (
            self.index.to(device),
            self.valid.to(device),
            self.cell_sector.to(device),
        )
        return self


def angular_labels(bev_mask: torch.Tensor, cell_sector: torch.Tensor, num_sectors: int) -> torch.Tensor:
    """Y_obj: sector k is 1 when any of its cells is 1 in M. bev_mask [..., H, W] -> float [..., K]."""
    lead = bev_mask.shape[:-2]
    flat = bev_mask.reshape(-1, bev_mask.shape[-2] * bev_mask.shape[-1]).float()  # (B', H*W)
    out = flat.new_zeros(flat.shape[0], num_sectors)
    out.scatter_reduce_(1, cell_sector.to(flat.device).expand_as(flat), flat, reduce="amax")
    return out.reshape(*lead, num_sectors)
