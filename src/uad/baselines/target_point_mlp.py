"""Target-point MLP: the ego-state MLP plus the route's target point (TransFuser's non-camera inputs).

Features: the ego-state MLP's 13 (ego motion, command, ego status) and the target point [2]
(`uad.data.synthetic.target_point`, planning frame); the MLP of `uad.baselines.mlp`. The same-input
baseline of a model with `use_target_point=true` and ego status: what the route alone steers.
"""

from __future__ import annotations

import torch

from uad.baselines.ego_state_mlp import ego_state_features
from uad.baselines.mlp import MLPBaseline


class TargetPointMLPBaseline(MLPBaseline):
    name = "target_point_mlp"
    title = "Target-point MLP"
    reads = ("ego_motion", "ego_status", "command", "target_point")

    def features(self, data: dict) -> torch.Tensor:
        state = ego_state_features(data["ego_motion"], data["command"], data["ego_status"])  # (B, 13)
        return torch.cat([state, data["target_point"].to(state.dtype)], 1)  # (B, 15)
