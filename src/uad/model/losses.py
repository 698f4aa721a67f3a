"""The five loss terms of UAD (paper Eq. 7). Each takes predictions and labels of one view."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F

from uad.geometry import rotate_points


def spatial_loss(logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """L_spat: BCE of objectness logits P_a [B, K] against Y_obj [B, K] (sectors or cells)."""
    return F.binary_cross_entropy_with_logits(logits, target.to(logits.dtype))


def dreaming_loss(
    kl: torch.Tensor, kl_sum=None, free_nats: float = 0.0, scope: str = "step", elements: int = 1
) -> torch.Tensor:
    """L_drm: KL(posterior || prior), already averaged over steps, sectors and channels per sample.

    With free nats (DreamerV3), the KL summed over sectors and channels (kl_sum [B, T], nats) counts
    no less than `free_nats` per step (scope "step") or summed over the steps ("sum"): a KL under the
    floor gets no gradient, so the posterior is not pushed further onto the prior. The value stays in
    the plain loss's units (per element: / `elements` = K*C, and / T for "sum"), equal to it above the floor.
    """
    if not free_nats:
        return kl.mean()
    if scope == "step":
        return kl_sum.clamp(min=free_nats).mean() / elements
    return kl_sum.sum(1).clamp(min=free_nats).mean() / (elements * kl_sum.shape[1])


def imitation_loss(
    traj: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor, sample_weight: torch.Tensor | None = None
) -> torch.Tensor:
    """L_imi: L1 distance |P_t - G_t|_1 averaged over the valid steps. traj, gt [B, T, 2], mask [B, T];
    sample_weight [B] makes it the weighted mean (the same scale, other samples emphasised)."""
    dist = (traj - gt).abs().sum(-1)  # (B, T)
    if sample_weight is not None:
        mask = mask * sample_weight[:, None].to(mask)
    return (dist * mask).sum() / mask.sum().clamp(min=1)


def prior_residual(prior: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """How far the expert's future lies from the non-visual prior's plan: the mean L2 over the valid
    steps [B] (metres). L2, so a rotated view has the residual of its original."""
    dist = (prior - gt).norm(dim=-1)  # (B, T)
    return (dist * mask).sum(1) / mask.sum(1).clamp(min=1)


def direction_loss(logits: torch.Tensor, labels: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """L_dir: cross-entropy of P_dir [B, T, 3] against Y_dir [B, T]; masked steps are ignored."""
    labels = torch.where(mask > 0, labels, torch.full_like(labels, -100))
    if not (labels >= 0).any():
        return logits.sum() * 0.0
    return F.cross_entropy(logits.flatten(0, 1), labels.flatten(), ignore_index=-100)


def consistency_loss(rotated: dict[float, torch.Tensor], traj: torch.Tensor) -> torch.Tensor:
    """L_cons = mean over t and r of |Rot_r^-1(P^r_t) - P^0_t|_1. rotated: degrees -> [B, T, 2]."""
    terms = [
        (rotate_points(pred, -math.radians(r)) - traj).abs().sum(-1).mean() for r, pred in rotated.items()
    ]
    return torch.stack(terms).mean()


def detection_loss(
    heatmap: torch.Tensor, box: torch.Tensor, targets: dict, box_weight: float
) -> torch.Tensor:
    """L_det (CenterPoint, Tab. 8 only): CenterNet's penalty-reduced focal loss (alpha 2, beta 4) of the
    class heatmap logits [B, G, H, W] against the Gaussian targets, per positive cell, plus box_weight x
    the L1 of the box code [B, D, H, W] at each GT box's centre cell (`DetectionHead.targets`)."""
    pred = torch.sigmoid(heatmap).clamp(1e-4, 1 - 1e-4)
    gt = targets["heatmap"]
    pos = gt.eq(1).to(pred.dtype)
    pos_term = torch.log(pred) * (1 - pred) ** 2 * pos
    neg_term = torch.log(1 - pred) * pred**2 * (1 - gt) ** 4 * (1 - pos)
    focal = -(pos_term.sum() + neg_term.sum()) / pos.sum().clamp(min=1)
    mask = targets["mask"].to(box.dtype)  # (B, M)
    index = targets["index"][:, None].expand(-1, box.shape[1], -1)  # (B, D, M)
    picked = box.flatten(2).gather(2, index).transpose(1, 2)  # (B, M, D)
    l1 = ((picked - targets["box"]).abs().mean(-1) * mask).sum() / mask.sum().clamp(min=1)
    return focal + box_weight * l1
