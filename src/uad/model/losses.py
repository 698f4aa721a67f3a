"""The five loss terms of UAD (paper Eq. 7). Each takes predictions and labels of one view."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F

from uad.geometry import rotate_points


def spatial_loss(logits: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """L_spat: BCE of objectness logits P_a [B, K] against Y_obj [B, K] (sectors or cells)."""
    return F.binary_cross_entropy_with_logits(logits, target.to(logits.dtype))


def dreaming_loss(kl: torch.Tensor) -> torch.Tensor:
    """L_drm: KL(posterior || prior), already averaged over steps, sectors and channels per sample."""
    return kl.mean()


def imitation_loss(traj: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """L_imi: L1 distance |P_t - G_t|_1 averaged over the valid steps. traj, gt [B, T, 2], mask [B, T]."""
    dist = (traj - gt).abs().sum(-1)  # (B, T)
    return (dist * mask).sum() / mask.sum().clamp(min=1)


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
