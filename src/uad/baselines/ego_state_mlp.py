"""Ego-state MLP, in the manner of AD-MLP: ego motion, command and the CAN-bus ego status.

Features: those of the ego-motion MLP plus `ego_status` (vx, vy, ax, ay, yaw rate, speed in the
planning frame); the MLP of `uad.baselines.mlp`. The same-input baseline of a model that reads ego
status, through the BEV encoder's CAN-bus embedding or in the planner (the paper's rows).
"""

from __future__ import annotations

import torch

from uad.baselines.features import motion_features
from uad.baselines.mlp import MLPBaseline


class EgoStateMLPBaseline(MLPBaseline):
    name = "ego_state_mlp"
    title = "Ego-state MLP"
    reads = ("ego_motion", "ego_status", "command")

    def features(self, data: dict) -> torch.Tensor:
        motion = motion_features(data["ego_motion"], data["command"])  # (B, 7)
        return torch.cat([motion, data["ego_status"].to(motion.dtype)], 1)  # (B, 13)
