"""Driving command and per-step direction labels derived from a trajectory (DESIGN.md §2).

Index order for both: 0 = RIGHT, 1 = LEFT, 2 = STRAIGHT (the UniAD command order).
"""

from __future__ import annotations

import torch

RIGHT, LEFT, STRAIGHT = 0, 1, 2
COMMAND_NAMES = ("right", "left", "straight")


def last_valid_step(mask: torch.Tensor) -> torch.Tensor:
    """mask [B, T] -> long [B]: the index of each sample's last valid step, -1 where it has none."""
    valid = mask > 0
    t = torch.arange(mask.shape[1], device=mask.device).expand_as(valid)
    return torch.where(valid, t, torch.full_like(t, -1)).amax(dim=1)


def command_from_trajectory(traj: torch.Tensor, mask: torch.Tensor, threshold: float = 2.0) -> torch.Tensor:
    """UniAD rule: x at the last valid future step; x >= 2 m RIGHT, x <= -2 m LEFT, else STRAIGHT.

    traj [B, T, 2], mask [B, T] -> long [B]. A sample without any valid step is STRAIGHT.
    """
    last = last_valid_step(mask)  # (B,)
    x = traj[torch.arange(traj.shape[0], device=traj.device), last.clamp(min=0), 0]
    command = torch.full_like(last, STRAIGHT)
    command = torch.where(x >= threshold, torch.full_like(last, RIGHT), command)
    command = torch.where(x <= -threshold, torch.full_like(last, LEFT), command)
    return torch.where(last >= 0, command, torch.full_like(last, STRAIGHT))


def direction_labels(traj: torch.Tensor, delta: float = 1.2) -> torch.Tensor:
    """Paper's Y_dir per step: straight if -delta < x_t < delta, left if x_t <= -delta, right if x_t >= delta.

    traj [..., T, 2] -> long [..., T].
    """
    x = traj[..., 0]
    labels = torch.full(x.shape, STRAIGHT, dtype=torch.long, device=traj.device)
    labels[x >= delta] = RIGHT
    labels[x <= -delta] = LEFT
    return labels
