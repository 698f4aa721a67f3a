"""Ego-state MLP, in the manner of AD-MLP: ego motion, command and the CAN-bus ego status.

Features: those of the ego-motion MLP plus `ego_status` (vx, vy, ax, ay, yaw rate, speed in the
planning frame); the MLP of `uad.baselines.mlp`. The same-input baseline of a model that reads ego
status, through the BEV encoder's CAN-bus embedding or in the planner (the paper's rows).
"""

from __future__ import annotations

import torch

from uad.baselines.features import motion_features
from uad.baselines.mlp import MLPBaseline


def ego_state_features(
    ego_motion: torch.Tensor, command: torch.Tensor, ego_status: torch.Tensor
) -> torch.Tensor:
    """[B, 13]: the ego-motion MLP's 7 features, then the 6 ego-status fields."""
    motion = motion_features(ego_motion, command)  # (B, 7)
    return torch.cat([motion, ego_status.to(motion.dtype)], 1)


class EgoStateMLPBaseline(MLPBaseline):
    name = "ego_state_mlp"
    title = "Ego-state MLP"
    reads = ("ego_motion", "ego_status", "command")

    def features(self, data: dict) -> torch.Tensor:
        return ego_state_features(data["ego_motion"], data["command"], data["ego_status"])  # (B, 13)
