"""Ego-motion MLP: what the strict model's non-camera inputs (`ego_motion`, `command`) alone can plan.

Features: the last frame-to-frame displacement (dx, dy), sin and cos - 1 of the last heading change
(from `ego_motion`, see `uad.baselines.features`) and the one-hot command; the MLP of
`uad.baselines.mlp`. The same-input baseline of a model that reads no ego status.
"""

from __future__ import annotations

import torch

from uad.baselines.features import motion_features
from uad.baselines.mlp import MLPBaseline


class EgoMotionMLPBaseline(MLPBaseline):
    name = "ego_motion_mlp"
    title = "Ego-motion MLP"
    reads = ("ego_motion", "command")

    def features(self, data: dict) -> torch.Tensor:
        return motion_features(data["ego_motion"], data["command"])  # (B, 7)
