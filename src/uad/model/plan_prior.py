"""A non-visual plan prior for the planner: a learned baseline, frozen, inside the model.

With `model.planner.prior=<baseline>` the plan is that baseline's plan plus the plan head's camera-
conditioned correction (the head's last layer starts at zero, so training starts from the prior).
Why: in the town, ego status (and the route's target point, where the model reads it) alone predict
most of the next 3 s, and a small MLP needs ~10^5 sample draws to learn that map, where a CPU budget
gives the camera model ~10^3; the prior hands the model the map, and whatever the correction adds on
top comes from the cameras. The prior is fitted with the baseline's own recipe and seed on the train
split at the start of fit (`train.py`), so it is the very baseline row of the tables; the checkpoint
carries it, and it never trains further. A rotated direction-aware view rotates the prior's plan with
the view (the prior is equivariant by construction rather than by learning).

| prior | the baseline | reads | the model must read |
|---|---|---|---|
| `ego_state_mlp` | `uad.baselines.ego_state_mlp` | ego motion, ego status, command | `use_ego_status` |
| `target_point_mlp` | `uad.baselines.target_point_mlp` | the same + the route's target point | `use_ego_status`, `use_target_point` |
"""

from __future__ import annotations

import torch
from torch import nn

from uad.baselines.ego_state_mlp import EgoStateMLPBaseline
from uad.baselines.target_point_mlp import TargetPointMLPBaseline

# prior name -> (baseline class, number of its features)
PRIOR_BASELINES = {
    "ego_state_mlp": (EgoStateMLPBaseline, 13),
    "target_point_mlp": (TargetPointMLPBaseline, 15),
}
PRIORS = tuple(PRIOR_BASELINES)


class PlanPrior(nn.Module):
    def __init__(self, name: str, num_steps: int):
        super().__init__()
        cls, num_features = PRIOR_BASELINES[name]
        self.name = name
        # the baseline's features, net and plan parametrisation, never fitted itself
        self.layout = cls(num_steps)
        # fitted, not drawn: forking the RNG leaves the model's other weights as without the prior
        with torch.random.fork_rng(devices=[]):
            self.net = self.layout.build_net(num_features)
        self.net.requires_grad_(False)
        self.register_buffer("mean", torch.zeros(num_features))
        self.register_buffer("std", torch.ones(num_features))
        self.register_buffer("fitted", torch.zeros((), dtype=torch.bool))

    def fit(self, inputs: dict, seed: int) -> PlanPrior:
        """Fit on a split's planning inputs (whole-split tensors, `planning_inputs()` of a data source)."""
        state = type(self.layout)(self.layout.num_steps).fit(inputs, seed=seed).state_dict()
        self.net.load_state_dict(state["net"])
        self.mean.copy_(state["mean"])
        self.std.copy_(state["std"])
        self.fitted.fill_(True)
        return self

    def train(self, mode: bool = True) -> PlanPrior:
        return super().train(False)  # frozen: no mode of its own

    @torch.no_grad()
    def forward(self, inputs: dict) -> torch.Tensor:
        """The model's inputs (the baseline's `reads` keys among them) -> prior plan [B, T, 2] (metres)."""
        if not bool(self.fitted):
            raise RuntimeError(
                f"model.planner.prior={self.name} is not fitted: train.py fits it on the train split "
                "before training and checkpoints carry it; call model.fit_plan_prior(inputs, seed) first"
            )
        z = (self.layout.features(self.layout.inputs_of(inputs)).float() - self.mean) / self.std  # (B, F)
        return self.layout.plan_of(self.net, z)
