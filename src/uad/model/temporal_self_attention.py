"""BEVFormer temporal self-attention: current BEV queries attend to the previous BEV, aligned by ego motion.

Alignment: the previous BEV lives in frame q-1's planning frame. For every current cell centre p
(frame q) we look up p' = E[q-1]^-1 E[q] p in frame q-1 (E[q] maps frame q into the queue's current
frame, see `uad.data.batch`) and bilinearly sample the previous BEV there (outside = 0). Attention is
deformable over two "frames" (aligned previous BEV, current queries) around each cell's own centre.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from uad.geometry import BevGrid
from uad.model.attention import deformable_sample


def align_previous_bev(
    prev: torch.Tensor, ego_prev: torch.Tensor, ego_cur: torch.Tensor, grid: BevGrid
) -> torch.Tensor:
    """prev [B, C, H, W] in frame q-1; ego_prev / ego_cur [B, 4, 4] -> prev resampled on frame q's grid."""
    xy = grid.cell_xy(prev.dtype).to(prev.device).reshape(-1, 2)  # (HW, 2)
    pts = torch.cat([xy, torch.zeros_like(xy[:, :1]), torch.ones_like(xy[:, :1])], -1)  # (HW, 4)
    cur_to_prev = torch.linalg.solve(ego_prev, ego_cur)  # E[q-1]^-1 E[q], (B, 4, 4)
    p = torch.einsum("bij,qj->bqi", cur_to_prev, pts)[..., :2] / grid.half_range  # (B, HW, 2) in [-1, 1]
    sample_grid = p.reshape(-1, grid.size, grid.size, 2)  # row i = y, column j = x, as grid_sample wants
    return F.grid_sample(prev, sample_grid, mode="bilinear", padding_mode="zeros", align_corners=False)


class TemporalSelfAttention(nn.Module):
    def __init__(self, channels: int, heads: int, points: int, bev_size: int):
        super().__init__()
        self.heads, self.points, self.size = heads, points, bev_size
        self.offsets = nn.Linear(2 * channels, heads * 2 * points * 2)
        self.weights = nn.Linear(2 * channels, heads * 2 * points)
        self.value = nn.Linear(channels, channels)
        self.out = nn.Linear(channels, channels)
        nn.init.zeros_(self.offsets.weight)
        nn.init.uniform_(self.offsets.bias, -0.5, 0.5)
        centres = (torch.arange(bev_size, dtype=torch.float32) + 0.5) / bev_size
        v, u = torch.meshgrid(centres, centres, indexing="ij")
        self.register_buffer("ref", torch.stack([u, v], -1).reshape(-1, 2), persistent=False)  # (HW, 2)

    def forward(self, query: torch.Tensor, prev: torch.Tensor) -> torch.Tensor:
        """query [B, HW, C], prev (aligned previous BEV, or the query itself) [B, HW, C] -> [B, HW, C]."""
        b, hw, c = query.shape
        hd, p = self.heads, self.points
        joint = torch.cat([query, prev], -1)  # (B, HW, 2C)
        off = self.offsets(joint).view(b, hw, hd, 2, p, 2) / self.size
        loc = self.ref[None, :, None, None, None] + off  # (B, HW, h, 2 frames, P, 2)
        attn = self.weights(joint).view(b, hw, hd, 2 * p).softmax(-1).view(b, hw, hd, 2, p)
        values = [
            self.value(x).transpose(1, 2).reshape(b, hd, c // hd, self.size, self.size) for x in (prev, query)
        ]
        return self.out(deformable_sample(values, loc, attn))
