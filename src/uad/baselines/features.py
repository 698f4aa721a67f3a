"""Non-camera features of the batch that the baselines share: the last frame-to-frame ego motion.

`ego_motion[b, q]` maps frame q's planning frame into the current one (DESIGN.md §3), queue ordered
oldest -> current, so `ego_motion[:, -2]` is the previous keyframe (0.5 s earlier; at a scene start
the sources repeat the first frame, which reads as standing still). Its translation is where the
previous origin lies in the current frame, so the last displacement is `-ego_motion[:, -2, :2, 3]`;
its rotation is R(yaw_prev - yaw_now), so the heading change is minus that angle.
"""

from __future__ import annotations

import torch

from uad.geometry.driving import COMMAND_NAMES


def last_displacement(ego_motion: torch.Tensor) -> torch.Tensor:
    """[B, Q, 4, 4] -> [B, 2]: how far the ego moved over the last queue step, current frame; 0 for Q = 1."""
    if ego_motion.shape[1] < 2:
        return ego_motion.new_zeros(ego_motion.shape[0], 2)
    return -ego_motion[:, -2, :2, 3]


def last_yaw_change(ego_motion: torch.Tensor) -> torch.Tensor:
    """[B, Q, 4, 4] -> [B]: heading change over the last queue step (rad, counter-clockwise > 0)."""
    if ego_motion.shape[1] < 2:
        return ego_motion.new_zeros(ego_motion.shape[0])
    rotation = ego_motion[:, -2, :2, :2]  # (B, 2, 2): previous frame -> current
    return -torch.atan2(rotation[:, 1, 0], rotation[:, 0, 0])


def motion_features(ego_motion: torch.Tensor, command: torch.Tensor) -> torch.Tensor:
    """[B, 7]: dx, dy (m), sin and cos - 1 of the yaw change, one-hot command (RIGHT, LEFT, STRAIGHT)."""
    yaw = last_yaw_change(ego_motion)
    onehot = torch.nn.functional.one_hot(command.long(), len(COMMAND_NAMES)).to(ego_motion.dtype)
    return torch.cat([last_displacement(ego_motion), yaw.sin()[:, None], yaw.cos()[:, None] - 1, onehot], 1)
