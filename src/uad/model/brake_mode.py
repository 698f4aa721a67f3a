"""A second plan mode for braking, chosen by a classifier (`model.planner.brake_mode`; off = the paper).

Why: behind a plan prior, the L1 imitation head learns the conditional median of the expert's
correction, and where the expert brakes for an obstacle on a small share of samples whose features
say so only faintly, that median is "no correction": the plan is the prior's, which drives into the
pedestrian (docs/closed_loop.md). Split the decision from the plan: a classifier says whether the
expert will brake (a BCE gradient on the rare event, weighted by `brake_pos_weight`), and a braking
mode, imitated on the braking samples alone, says how. Training teacher-forces the mode by the label;
evaluation and driving take the braking mode where the classifier's probability exceeds one half.

The label is label-free, from the expert's own future against the prior's plan: the expert travels
less than `brake_ratio` of the distance the prior plans, over a prior plan of at least `MIN_PLAN_M`
(a car at a stand does not brake). Distances, so a rotated view has its original's label.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn

from uad.geometry.driving import last_valid_step

MIN_PLAN_M = 1.0  # m: shorter prior plans (at a stand, setting off) are never braking samples


class BrakeMode(nn.Module):
    """The braking mode's regression MLP (fused [B, T, C] -> per-step displacement [B, T, 2], built like
    the main mode's, last layer zeroed behind a prior) and the classifier MLP (C -> 1); the planner
    builds both with its own MLP layout."""

    def __init__(self, regression: nn.Module, classifier: nn.Module):
        super().__init__()
        self.regression = regression
        self.classifier = classifier

    def forward(self, fused: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """fused [B, T, C] (the plan head's fused features) -> braking plan deltas cumulated [B, T, 2]
        (metres, before the prior is added), braking logit [B] (over the features of every step)."""
        traj = self.regression(fused).cumsum(1)
        logit = self.classifier(fused.mean(1))[:, 0]
        return traj, logit


def brake_labels(prior: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor, ratio: float) -> torch.Tensor:
    """bool [B]: the expert's future (gt [B, T, 2], mask [B, T]) ends short of `ratio` x the prior
    plan's (prior [B, T, 2]) reach at the last valid step; samples without a valid step are False."""
    last = last_valid_step(mask)  # (B,): -1 where no step is valid
    index = last.clamp(min=0)[:, None, None].expand(-1, 1, 2)
    gt_reach = gt.gather(1, index)[:, 0].norm(dim=-1)  # (B,)
    prior_reach = prior.gather(1, index)[:, 0].norm(dim=-1)
    return (last >= 0) & (prior_reach >= MIN_PLAN_M) & (gt_reach < ratio * prior_reach)


def brake_loss(logit: torch.Tensor, labels: torch.Tensor, pos_weight: float) -> torch.Tensor:
    """BCE of the braking logit [B] against the labels [B] (braking samples weighted by pos_weight)."""
    weight = logit.new_tensor(pos_weight)
    return F.binary_cross_entropy_with_logits(logit, labels.to(logit.dtype), pos_weight=weight)


def select_mode(go: torch.Tensor, brake: torch.Tensor, logit: torch.Tensor) -> torch.Tensor:
    """The plan [B, T, 2] that evaluation and driving take: the braking mode where p(brake) > 0.5."""
    return torch.where((logit > 0)[:, None, None], brake, go)
