"""A non-visual plan prior for the ⋄ planner: the ego-state MLP baseline, frozen, inside the model.

With `model.planner.prior=ego_state_mlp` the plan is the prior's plan plus the plan head's camera-
conditioned correction (the head's last layer starts at zero, so training starts from the prior).
Why: in the town, ego status alone predicts most of the next 3 s, and a small MLP needs ~10^5
sample draws to learn that map, where a CPU budget gives the camera model ~10^3; the prior hands the
model the map, and whatever the correction adds on top comes from the cameras. The prior is fitted
with the baseline's own recipe and seed on the train split at the start of fit (`train.py`), so it is
the very ego-state MLP row of the tables; the checkpoint carries it, and it never trains further.
A rotated direction-aware view rotates the prior's plan with the view (the prior is equivariant by
construction rather than by learning).
"""

from __future__ import annotations

import torch
from torch import nn

from uad.baselines.ego_state_mlp import EgoStateMLPBaseline, ego_state_features

PRIORS = ("ego_state_mlp",)
NUM_FEATURES = 13  # ego_state_features: 7 motion + 6 ego status


class EgoStatePrior(nn.Module):
    def __init__(self, num_steps: int):
        super().__init__()
        # the baseline's net and plan parametrisation, never fitted itself
        self.layout = EgoStateMLPBaseline(num_steps)
        # fitted, not drawn: forking the RNG leaves the model's other weights as without the prior
        with torch.random.fork_rng(devices=[]):
            self.net = self.layout.build_net(NUM_FEATURES)
        self.net.requires_grad_(False)
        self.register_buffer("mean", torch.zeros(NUM_FEATURES))
        self.register_buffer("std", torch.ones(NUM_FEATURES))
        self.register_buffer("fitted", torch.zeros((), dtype=torch.bool))

    def fit(self, inputs: dict, seed: int) -> EgoStatePrior:
        """Fit on a split's planning inputs (whole-split tensors, `planning_inputs()` of a data source)."""
        state = EgoStateMLPBaseline(self.layout.num_steps).fit(inputs, seed=seed).state_dict()
        self.net.load_state_dict(state["net"])
        self.mean.copy_(state["mean"])
        self.std.copy_(state["std"])
        self.fitted.fill_(True)
        return self

    def train(self, mode: bool = True) -> EgoStatePrior:
        return super().train(False)  # frozen: no mode of its own

    @torch.no_grad()
    def forward(
        self, ego_motion: torch.Tensor, ego_status: torch.Tensor, command: torch.Tensor
    ) -> torch.Tensor:
        """ego_motion [B, Q, 4, 4], ego_status [B, 6], command [B] -> prior plan [B, T, 2] (metres)."""
        if not bool(self.fitted):
            raise RuntimeError(
                "model.planner.prior=ego_state_mlp is not fitted: train.py fits it on the train split "
                "before training and checkpoints carry it; call model.fit_plan_prior(inputs, seed) first"
            )
        z = (ego_state_features(ego_motion, command, ego_status).float() - self.mean) / self.std  # (B, 13)
        return self.layout.plan_of(self.net, z)
