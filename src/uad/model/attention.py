"""Attention primitives shared by the modules: masked multi-head cross-attention (SDPA) and
multi-scale deformable sampling written with `F.grid_sample` (no compiled ops).
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn


class MaskedCrossAttention(nn.Module):
    """Multi-head cross-attention through `F.scaled_dot_product_attention` with a boolean mask.

    A masked key gets exactly zero weight. A query whose keys are all masked (an empty sector)
    attends to nothing and outputs exactly 0, instead of the NaN a fully masked softmax gives.
    """

    def __init__(self, channels: int, heads: int):
        super().__init__()
        self.heads = heads
        self.q = nn.Linear(channels, channels)
        self.kv = nn.Linear(channels, 2 * channels)
        self.out = nn.Linear(channels, channels)

    def forward(
        self, query: torch.Tensor, key: torch.Tensor, mask: torch.Tensor | None = None
    ) -> torch.Tensor:
        """query [*, Lq, C], key [*, Lk, C], mask bool broadcastable to [*, Lq, Lk] (True = attend)."""
        lead, lq, c = query.shape[:-2], query.shape[-2], query.shape[-1]
        lk = key.shape[-2]
        d = c // self.heads
        q = self.q(query).reshape(-1, lq, self.heads, d).transpose(1, 2)  # (B', h, Lq, d)
        k, v = self.kv(key).reshape(-1, lk, 2, self.heads, d).permute(2, 0, 3, 1, 4)  # 2 x (B', h, Lk, d)
        if mask is None:
            out = F.scaled_dot_product_attention(q, k, v)
            return self.out(out.transpose(1, 2).reshape(*lead, lq, c))
        mask = mask.expand(*lead, lq, lk).reshape(-1, 1, lq, lk)  # (B', 1, Lq, Lk)
        any_key = mask.any(-1, keepdim=True)  # (B', 1, Lq, 1)
        out = F.scaled_dot_product_attention(q, k, v, attn_mask=mask | ~any_key)
        out = self.out(out.transpose(1, 2).reshape(-1, lq, c))  # (B', Lq, C)
        return (out * any_key[:, 0]).reshape(*lead, lq, c)


def deformable_sample(
    values: list[torch.Tensor], locations: torch.Tensor, weights: torch.Tensor
) -> torch.Tensor:
    """Multi-scale deformable attention core.

    values: L maps [B', heads, D, h_l, w_l]; locations [B', Q, heads, L, P, 2] as (u, v) in [0, 1]
    of each map (outside = zero padding); weights [B', Q, heads, L, P] -> [B', Q, heads * D].
    """
    bq, nq, heads = locations.shape[:3]
    out = None
    for lvl, value in enumerate(values):
        d = value.shape[2]
        grid = (2.0 * locations[:, :, :, lvl] - 1.0).transpose(1, 2).flatten(0, 1)  # (B'*h, Q, P, 2)
        sampled = F.grid_sample(
            value.flatten(0, 1), grid, mode="bilinear", padding_mode="zeros", align_corners=False
        )  # (B'*h, D, Q, P)
        w = weights[:, :, :, lvl].transpose(1, 2).flatten(0, 1)  # (B'*h, Q, P)
        term = torch.einsum("ndqp,nqp->nqd", sampled, w)  # (B'*h, Q, D)
        out = term if out is None else out + term
    return out.reshape(bq, heads, nq, d).transpose(1, 2).reshape(bq, nq, heads * d)


class FeedForward(nn.Module):
    """Post-norm transformer FFN block: x + MLP(x), then LayerNorm."""

    def __init__(self, channels: int, hidden: int):
        super().__init__()
        self.mlp = nn.Sequential(
            nn.Linear(channels, hidden), nn.ReLU(inplace=True), nn.Linear(hidden, channels)
        )
        self.norm = nn.LayerNorm(channels)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.norm(x + self.mlp(x))
