"""BEVFormer spatial cross-attention in pure PyTorch.

Every BEV query owns a pillar of 3D points (cell centre x heights, planning frame). The pillar is
projected into each camera with `lidar2img`; a camera *sees* the query when any pillar point has
positive depth and lands inside the image. Only seen (query, camera) pairs are computed: the
queries are rebatched per camera (padded to the longest list, as BEVFormer does), sample the
camera's multi-scale features around their projections, and the result is averaged over the
cameras that see the query (a query no camera sees gets 0).
"""

from __future__ import annotations

import torch
from torch import nn

from uad.model.attention import deformable_sample


def project_pillars(
    pillars: torch.Tensor, lidar2img: torch.Tensor, image_hw: tuple[int, int], eps: float = 1e-5
) -> tuple[torch.Tensor, torch.Tensor]:
    """pillars [HW, Z, 3], lidar2img [B, N, 4, 4] -> uv in [0, 1] [B, N, HW, Z, 2], hit bool [B, N, HW]."""
    homog = torch.cat([pillars, torch.ones_like(pillars[..., :1])], -1)  # (HW, Z, 4)
    cam = torch.einsum("bnij,qzj->bnqzi", lidar2img, homog)  # (B, N, HW, Z, 4)
    depth = cam[..., 2]
    uv = cam[..., :2] / depth.clamp(min=eps)[..., None]
    uv = uv / uv.new_tensor([image_hw[1], image_hw[0]])
    inside = (depth > eps) & (uv > 0).all(-1) & (uv < 1).all(-1)  # (B, N, HW, Z)
    return uv, inside.any(-1)


class SpatialCrossAttention(nn.Module):
    def __init__(self, channels: int, heads: int, levels: int, heights: int, points: int, chunk: int):
        super().__init__()
        self.heads, self.levels, self.heights, self.points, self.chunk = heads, levels, heights, points, chunk
        samples = heads * levels * heights * points
        self.offsets = nn.Linear(channels, samples * 2)
        self.weights = nn.Linear(channels, samples)
        self.value = nn.Linear(channels, channels)
        self.out = nn.Linear(channels, channels)
        nn.init.zeros_(self.offsets.weight)
        nn.init.uniform_(self.offsets.bias, -0.5, 0.5)  # start with small pixel offsets around the projection

    def forward(
        self,
        query: torch.Tensor,
        feats: list[torch.Tensor],
        uv: torch.Tensor,
        hit: torch.Tensor,
    ) -> torch.Tensor:
        """query [B, HW, C], feats L x [B, N, C, h, w], uv [B, N, HW, Z, 2], hit [B, N, HW] -> [B, HW, C]."""
        b, hw, c = query.shape
        n = hit.shape[1]
        count = hit.sum(-1)  # (B, N)
        length = max(int(count.max()), 1)
        order = torch.argsort((~hit).to(torch.uint8), dim=-1, stable=True)[
            ..., :length
        ]  # (B, N, L) seen first
        slot_valid = torch.gather(hit, -1, order)  # (B, N, L)
        q = torch.gather(query[:, None].expand(b, n, hw, c), 2, order[..., None].expand(b, n, length, c))
        ref = torch.gather(
            uv, 2, order[..., None, None].expand(b, n, length, self.heights, 2)
        )  # (B, N, L, Z, 2)
        values = []
        for f in feats:
            _, _, _, h, w = f.shape
            v = self.value(f.flatten(3).transpose(-1, -2))  # (B, N, h*w, C)
            values.append(v.transpose(-1, -2).reshape(b * n, self.heads, c // self.heads, h, w))
        sizes = query.new_tensor([[f.shape[-1], f.shape[-2]] for f in feats])  # (L, 2) as (w, h)
        q = q.reshape(b * n, length, c)
        ref = ref.reshape(b * n, length, self.heights, 2)
        outs = []
        for s in range(0, length, self.chunk):
            outs.append(self._sample(q[:, s : s + self.chunk], ref[:, s : s + self.chunk], values, sizes))
        out = torch.cat(outs, 1).reshape(b, n, length, c) * slot_valid[..., None]  # (B, N, L, C)
        total = query.new_zeros(b, hw, c)  # under autocast `out` may be bf16: sum in the query's dtype
        total.scatter_add_(
            1,
            order.reshape(b, n * length)[..., None].expand(-1, -1, c),
            out.reshape(b, -1, c).to(total.dtype),
        )
        total = total / hit.sum(1).clamp(min=1)[..., None]  # mean over the cameras that see the query
        return self.out(total)

    def _sample(self, q, ref, values, sizes):
        """q [B', Lc, C], ref [B', Lc, Z, 2] -> [B', Lc, C]."""
        bq, lc, _ = q.shape
        hd, lv, z, p = self.heads, self.levels, self.heights, self.points
        off = self.offsets(q).view(bq, lc, hd, lv, z, p, 2) / sizes[None, None, None, :, None, None]
        loc = ref[:, :, None, None, :, None] + off  # (B', Lc, h, L, Z, P, 2)
        attn = self.weights(q).view(bq, lc, hd, lv * z * p).softmax(-1).view(bq, lc, hd, lv, z * p)
        return deformable_sample(values, loc.flatten(4, 5), attn)
