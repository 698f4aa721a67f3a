"""Angular partition of F_b and the angular perception pretext (objectness per sector).

`Partition` turns F_b [B, C, H, W] into tokens F_a [B, K, N, C] plus a padding mask [K, N]:
with `angular=True` through the shared `uad.geometry.SectorPartition` (K = 360/theta sectors, zero
padded), with `angular=False` (the no-angular ablation) every BEV cell is its own token (K = H*W,
N = 1). Either way it is one gather, no loop over sectors, and labels use the same cell->token index.
"""

from __future__ import annotations

import math

import torch
from torch import nn

from uad.geometry import BevGrid, SectorPartition, angular_labels
from uad.geometry.sectors import gather_cells
from uad.model.attention import FeedForward, MaskedCrossAttention
from uad.model.config import PerceptionConfig


def angle_encoding(phi: torch.Tensor, channels: int) -> torch.Tensor:
    """Fourier features on the circle, [K] radians -> [K, C]; periodic, so sector K-1 neighbours sector 0."""
    m = torch.arange(1, channels // 2 + 1, dtype=torch.float64)
    arg = phi.double()[:, None] * m  # (K, C/2)
    return torch.cat([arg.cos(), arg.sin()], -1).float()


def position_encoding(xy: torch.Tensor, half_range: float, size: int, channels: int) -> torch.Tensor:
    """Sinusoidal encoding of cell centres [K, 2] metres -> [K, C] (frequencies up to the grid's Nyquist)."""
    freq = torch.linspace(0.5, size / 2, channels // 4, dtype=torch.float64) * math.pi
    arg = (xy.double() / half_range)[..., None] * freq  # (K, 2, C/4)
    return torch.cat([arg.cos(), arg.sin()], -1).flatten(1).float()


class Partition(nn.Module):
    """Cell -> token gather; buffers move with the module, so no per-call device copies."""

    def __init__(self, grid: BevGrid, theta: float, angular: bool, channels: int):
        super().__init__()
        self.grid, self.angular = grid, angular
        hw = grid.size * grid.size
        if angular:
            sectors = SectorPartition(grid, theta)
            index, valid, cell_token = sectors.index, sectors.valid, sectors.cell_sector
            phi = (torch.arange(sectors.num_sectors, dtype=torch.float64) + 0.5) * math.radians(theta)
            encoding = angle_encoding(phi, channels)
        else:
            index, valid, cell_token = (
                torch.arange(hw)[:, None],
                torch.ones(hw, 1, dtype=torch.bool),
                torch.arange(hw),
            )
            encoding = position_encoding(grid.cell_xy().reshape(hw, 2), grid.half_range, grid.size, channels)
        self.num_tokens, self.max_cells = index.shape
        self.register_buffer("index", index, persistent=False)  # (K, N) flat cell index
        self.register_buffer("valid", valid, persistent=False)  # (K, N) False on padding
        self.register_buffer("cell_token", cell_token, persistent=False)  # (H*W,) token of every cell
        self.register_buffer("encoding", encoding, persistent=False)  # (K, C) angle / position encoding

    def forward(self, bev: torch.Tensor) -> torch.Tensor:
        """F_b [B, C, H, W] -> F_a [B, K, N, C], exactly zero on padding."""
        return gather_cells(bev, self.index, self.valid)

    def labels(self, bev_mask: torch.Tensor) -> torch.Tensor:
        """Y_obj [B, K] from M [B, H, W] with the same index as the features."""
        return angular_labels(bev_mask, self.cell_token, self.num_tokens)

    def neighbours(self, window: int) -> tuple[torch.Tensor, torch.Tensor] | None:
        """Tokens each token's points attend to in the circular update: ([K, M] index, [K, M] valid).

        Sectors: k-w .. k+w, wrapping around. Cells: the (2w+1)^2 square window, clipped at the grid
        edge. None means all K tokens (window -1, or a window that already covers every sector).
        """
        k = self.num_tokens
        if window < 0 or (self.angular and 2 * window + 1 >= k):
            return None
        if self.angular:
            offs = torch.arange(-window, window + 1)
            return (torch.arange(k)[:, None] + offs) % k, torch.ones(k, offs.numel(), dtype=torch.bool)
        s = self.grid.size
        d = torch.arange(-window, window + 1)
        di, dj = torch.meshgrid(d, d, indexing="ij")
        rows = torch.arange(k) // s
        cols = torch.arange(k) % s
        r, c = rows[:, None] + di.flatten(), cols[:, None] + dj.flatten()  # (K, M)
        valid = (r >= 0) & (r < s) & (c >= 0) & (c < s)
        return (r.clamp(0, s - 1) * s + c.clamp(0, s - 1)), valid


class AngularPerception(nn.Module):
    """Angular queries Q_a (learned + encoding) attend to their own token's points; objectness logits P_a."""

    def __init__(self, cfg: PerceptionConfig, channels: int, num_tokens: int, with_head: bool):
        super().__init__()
        self.queries = nn.Parameter(torch.randn(num_tokens, channels) * 0.02)
        self.attn = MaskedCrossAttention(channels, cfg.heads)
        self.norm = nn.LayerNorm(channels)
        self.ffn = FeedForward(channels, cfg.ffn_dim)
        self.objectness = nn.Linear(channels, 1) if with_head else None  # not built when loss.spat = 0

    def forward(self, feats: torch.Tensor, valid: torch.Tensor, encoding: torch.Tensor):
        """F_a [B, K, N, C], valid [K, N], encoding [K, C] -> Q_a [B, K, C], logits [B, K] | None."""
        b = feats.shape[0]
        q = (self.queries + encoding)[None].expand(b, -1, -1)  # (B, K, C)
        s = self.attn(q[:, :, None], feats, valid[:, None, :])[:, :, 0]  # (B, K, C), own token only
        q = self.ffn(self.norm(q + s))
        logits = None if self.objectness is None else self.objectness(q)[..., 0]
        return q, logits
