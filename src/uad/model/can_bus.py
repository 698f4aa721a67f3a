"""The CAN-bus embedding of BEVFormer (UniAD's `use_can_bus=True`): ego motion and status on every BEV query.

BEVFormer adds an MLP embedding of the CAN-bus vector (the ego's translation and rotation since the
previous frame, its velocity, acceleration and yaw rate) to each BEV query before the encoder layers.
Ours is built from the batch: the motion since the previous queue frame from `ego_motion`, and
`ego_status` of the current frame. History frames reuse the current frame's status (0.5 s older in
truth): the batch carries no per-frame status, and those frames run without gradient anyway. Every
component is divided by a fixed scale (`CAN_BUS_SCALE`) so the MLP sees inputs of order one.
"""

from __future__ import annotations

import torch
from torch import nn

# dx, dy (m per 0.5 s), sin and cos-1 of the yaw change, vx, vy (m/s), ax, ay (m/s^2), yaw rate (rad/s), speed
CAN_BUS_FIELDS = ("dx", "dy", "sin_dyaw", "cos_dyaw_m1", "vx", "vy", "ax", "ay", "yaw_rate", "speed")
CAN_BUS_SCALE = (5.0, 5.0, 0.2, 0.02, 10.0, 10.0, 3.0, 3.0, 0.5, 10.0)
EGO_STATUS_SCALE = CAN_BUS_SCALE[
    4:
]  # the ego_status part (vx, vy, ax, ay, yaw rate, speed); the planner uses it too


def frame_motion(ego_motion: torch.Tensor) -> torch.Tensor:
    """ego_motion [B, Q, 4, 4] (frame q -> current) -> [B, Q, 4]: (dx, dy, sin dyaw, cos dyaw - 1) of
    frame q's origin and heading in frame q-1; zero for the first frame of the queue."""
    rel = torch.linalg.solve(ego_motion[:, :-1], ego_motion[:, 1:])  # (B, Q-1, 4, 4): frame q -> q-1
    motion = torch.stack([rel[..., 0, 3], rel[..., 1, 3], rel[..., 1, 0], rel[..., 0, 0] - 1.0], -1)
    return torch.cat([motion.new_zeros(motion.shape[0], 1, 4), motion], 1)


def can_bus_vector(ego_motion: torch.Tensor, ego_status: torch.Tensor) -> torch.Tensor:
    """-> [B, Q, 10] normalised CAN-bus vector of every queue frame (fields `CAN_BUS_FIELDS`)."""
    q = ego_motion.shape[1]
    status = ego_status[:, None].expand(-1, q, -1)  # (B, Q, 6)
    raw = torch.cat([frame_motion(ego_motion), status], -1)
    return raw / raw.new_tensor(CAN_BUS_SCALE)


class CanBusEmbedding(nn.Module):
    """[B, Q, 10] -> [B, Q, C], added to every BEV query of that frame (BEVFormer's can_bus_mlp)."""

    def __init__(self, channels: int):
        super().__init__()
        self.mlp = nn.Sequential(
            nn.Linear(len(CAN_BUS_FIELDS), channels // 2),
            nn.ReLU(inplace=True),
            nn.Linear(channels // 2, channels),
            nn.ReLU(inplace=True),
            nn.LayerNorm(channels),
        )

    def forward(self, ego_motion: torch.Tensor, ego_status: torch.Tensor) -> torch.Tensor:
        return self.mlp(can_bus_vector(ego_motion, ego_status))
