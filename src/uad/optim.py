"""Optimiser parameter groups and the warm-up + cosine schedule (UniAD / BEVFormer recipe)."""

from __future__ import annotations

import math

import torch


def param_groups(model: torch.nn.Module, lr: float, backbone_lr_mult: float) -> list[dict]:
    """Two groups: the image backbone at lr * backbone_lr_mult, everything else at lr."""
    backbone, rest = [], []
    for name, param in model.named_parameters():
        if not param.requires_grad:
            continue
        (backbone if name.startswith("backbone.") else rest).append(param)
    groups = [{"params": rest, "lr": lr, "name": "main"}]
    if backbone:
        groups.append({"params": backbone, "lr": lr * backbone_lr_mult, "name": "backbone"})
    return groups


def warmup_cosine(
    optimizer: torch.optim.Optimizer,
    total_steps: int,
    warmup_steps: int = 500,
    warmup_ratio: float = 1.0 / 3.0,
    min_lr_ratio: float = 1e-3,
) -> torch.optim.lr_scheduler.LambdaLR:
    """Linear warm-up from warmup_ratio * lr to lr, then cosine decay to min_lr_ratio * lr at total_steps."""
    warmup_steps = max(0, min(warmup_steps, total_steps - 1))

    def factor(step: int) -> float:
        if step < warmup_steps:
            return warmup_ratio + (1.0 - warmup_ratio) * step / max(1, warmup_steps)
        progress = min(1.0, (step - warmup_steps) / max(1, total_steps - warmup_steps))
        return min_lr_ratio + (1.0 - min_lr_ratio) * 0.5 * (1.0 + math.cos(math.pi * progress))

    return torch.optim.lr_scheduler.LambdaLR(optimizer, factor)
