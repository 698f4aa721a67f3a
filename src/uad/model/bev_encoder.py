"""BEVFormer-style BEV encoder: learned BEV queries -> F_b [B, C, Hb, Wb] in the planning frame.

Layer = temporal self-attention, norm, spatial cross-attention, norm, FFN (+ norm), as in BEVFormer.
Over a queue (index 0 oldest .. Q-1 current) the frames are encoded in order, each attending to the
previous frame's BEV aligned by ego motion; history frames run under `torch.no_grad` (BEVFormer).
The first frame of a queue attends to its own queries instead of a previous BEV. With `can_bus`
on (UniAD / BEVFormer), an MLP embedding of each frame's ego motion and status is added to every BEV
query of that frame (`uad.model.can_bus`); off, the encoder reads `ego_motion` only to align.
"""

from __future__ import annotations

import torch
from torch import nn

from uad.geometry import BevGrid
from uad.model.attention import FeedForward
from uad.model.can_bus import CanBusEmbedding
from uad.model.config import EncoderConfig
from uad.model.spatial_cross_attention import SpatialCrossAttention, project_pillars
from uad.model.temporal_self_attention import TemporalSelfAttention, align_previous_bev


class EncoderLayer(nn.Module):
    def __init__(self, cfg: EncoderConfig, channels: int, levels: int, bev_size: int):
        super().__init__()
        self.temporal = TemporalSelfAttention(channels, cfg.heads, cfg.temporal_points, bev_size)
        self.spatial = SpatialCrossAttention(
            channels, cfg.heads, levels, len(cfg.pillar_heights), cfg.points, cfg.chunk
        )
        self.norm1, self.norm2 = nn.LayerNorm(channels), nn.LayerNorm(channels)
        self.ffn = FeedForward(channels, cfg.ffn_dim)

    def forward(self, q, pos, prev, feats, uv, hit):
        q = self.norm1(q + self.temporal(q + pos, q if prev is None else prev))
        q = self.norm2(q + self.spatial(q + pos, feats, uv, hit))
        return self.ffn(q)


class BEVEncoder(nn.Module):
    def __init__(self, cfg: EncoderConfig, channels: int, levels: int, grid: BevGrid):
        super().__init__()
        self.grid = grid
        hw = grid.size * grid.size
        self.queries = nn.Parameter(torch.randn(hw, channels) * 0.02)
        self.row_embed = nn.Parameter(torch.randn(grid.size, channels // 2) * 0.02)
        self.col_embed = nn.Parameter(torch.randn(grid.size, channels // 2) * 0.02)
        xy = grid.cell_xy().reshape(hw, 1, 2).expand(hw, len(cfg.pillar_heights), 2)
        z = torch.tensor(cfg.pillar_heights, dtype=torch.float32).view(1, -1, 1).expand(hw, -1, 1)
        self.register_buffer("pillars", torch.cat([xy, z], -1), persistent=False)  # (HW, Z, 3)
        self.layers = nn.ModuleList(EncoderLayer(cfg, channels, levels, grid.size) for _ in range(cfg.layers))
        self.can_bus = CanBusEmbedding(channels) if cfg.can_bus else None

    def position(self) -> torch.Tensor:
        s = self.grid.size
        rows = self.row_embed[:, None].expand(s, s, -1)
        cols = self.col_embed[None].expand(s, s, -1)
        return torch.cat([rows, cols], -1).reshape(s * s, -1)  # (HW, C)

    def encode_frame(self, feats, lidar2img, image_hw, prev, can_bus=None):
        """feats L x [B, N, C, h, w], lidar2img [B, N, 4, 4], prev [B, HW, C] | None,
        can_bus [B, C] | None (this frame's embedding) -> [B, HW, C]."""
        b = lidar2img.shape[0]
        uv, hit = project_pillars(self.pillars, lidar2img, image_hw)
        q = self.queries[None].expand(b, -1, -1)
        if can_bus is not None:
            q = q + can_bus[:, None]
        pos = self.position()[None]
        for layer in self.layers:
            q = layer(q, pos, prev, feats, uv, hit)
        return q

    def forward(self, feats, lidar2img, ego_motion, image_hw, ego_status=None) -> torch.Tensor:
        """feats L x [B, Q, N, C, h, w], lidar2img [B, Q, N, 4, 4], ego_motion [B, Q, 4, 4],
        ego_status [B, E] (read only with can_bus) -> [B, C, Hb, Wb]."""
        b, nq = lidar2img.shape[:2]
        s = self.grid.size
        can_bus = None
        if self.can_bus is not None:
            if ego_status is None:
                raise KeyError("model.encoder.can_bus=true but the batch has no 'ego_status'")
            can_bus = self.can_bus(ego_motion, ego_status)  # (B, Q, C)
        prev = None
        for t in range(nq):
            with torch.set_grad_enabled(torch.is_grad_enabled() and t == nq - 1):
                if prev is not None:
                    prev_map = prev.transpose(1, 2).reshape(b, -1, s, s)  # (B, C, H, W)
                    aligned = align_previous_bev(prev_map, ego_motion[:, t - 1], ego_motion[:, t], self.grid)
                    prev = aligned.flatten(2).transpose(1, 2)  # (B, HW, C)
                frame_can_bus = None if can_bus is None else can_bus[:, t]
                prev = self.encode_frame(
                    [f[:, t] for f in feats], lidar2img[:, t], image_hw, prev, frame_can_bus
                )
        return prev.transpose(1, 2).reshape(b, -1, s, s)
