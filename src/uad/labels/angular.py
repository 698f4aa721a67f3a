"""Angular labels Y_obj and rotated masks, as thin names over the shared geometry (DESIGN.md §2, §5).

Nothing here re-derives a convention: Y_obj comes from `uad.geometry.angular_labels` with the
partition's cell -> sector index, and M rotates with `uad.geometry.rotate_bev`.
"""

from __future__ import annotations

import torch

from uad.geometry import SectorPartition, angular_labels
from uad.geometry import rotate_bev as rotate_mask


def sector_labels(bev_mask: torch.Tensor, partition: SectorPartition) -> torch.Tensor:
    """Y_obj: M [..., H, W] -> float [..., K], 1 where any cell of the sector is 1."""
    if tuple(bev_mask.shape[-2:]) != (partition.grid.size, partition.grid.size):
        raise ValueError(
            f"BEV mask of shape {tuple(bev_mask.shape[-2:])} does not match the partition grid "
            f"{partition.grid.size}x{partition.grid.size}"
        )
    return angular_labels(bev_mask, partition.cell_sector, partition.num_sectors)


def rotated_sector_labels(bev_mask: torch.Tensor, partition: SectorPartition, angle_deg: float):
    """Labels of a rotated view: rotate M first, then take Y_obj with the same partition."""
    return sector_labels(rotate_mask(bev_mask, angle_deg), partition)


__all__ = ["rotate_mask", "rotated_sector_labels", "sector_labels"]
