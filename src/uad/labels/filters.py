"""ROI filters with the paper's defaults (appendix, "Settings for ROI Generation").

- confidence threshold: keep ROIs with score >= threshold (0.35);
- prompt words: keep ROIs whose class group is one of the prompt words (vehicle, pedestrian, barrier);
- rule filter: drop ROIs wider than half the image width or taller than half the image height.
"""

from __future__ import annotations

import torch

from uad.classes import GROUPS

ROI_FIELDS = ("boxes", "cam", "score", "label")


def prompt_groups(prompts) -> list[int]:
    """Prompt words -> class group indices; an unknown word is an error naming the known ones."""
    if isinstance(prompts, str):
        prompts = [prompts]
    words = [str(p).strip().lower() for p in prompts]
    unknown = [w for w in words if w not in GROUPS]
    if unknown:
        raise ValueError(f"unknown prompt word(s) {unknown}; known prompt words: {', '.join(GROUPS)}")
    if not words:
        raise ValueError(f"empty prompt word list; choose from: {', '.join(GROUPS)}")
    return sorted({GROUPS.index(w) for w in words})


def select_rois(rois: dict, keep: torch.Tensor) -> dict:
    return {k: rois[k][keep] for k in ROI_FIELDS}


def empty_rois() -> dict:
    return {
        "boxes": torch.zeros(0, 4),
        "cam": torch.zeros(0, dtype=torch.long),
        "score": torch.zeros(0),
        "label": torch.zeros(0, dtype=torch.long),
    }


class RoiFilter:
    """The three filters of the paper, applied in that order; each can be switched off in config."""

    def __init__(self, conf_threshold: float | None = 0.35, prompts=GROUPS, rule_filter: bool = True):
        if conf_threshold is not None and not 0.0 <= conf_threshold <= 1.0:
            raise ValueError(f"conf_threshold must be in [0, 1] or null, got {conf_threshold}")
        self.conf_threshold = conf_threshold
        self.groups = prompt_groups(prompts)
        self.rule_filter = bool(rule_filter)

    def __call__(self, rois: dict, image_size) -> dict:
        height, width = (float(s) for s in image_size)
        keep = torch.isin(rois["label"], torch.tensor(self.groups, dtype=torch.long))
        if self.conf_threshold is not None:
            keep &= rois["score"] >= self.conf_threshold
        if self.rule_filter:
            size = rois["boxes"][:, 2:] - rois["boxes"][:, :2]  # (M, 2) width, height
            keep &= (size[:, 0] <= 0.5 * width) & (size[:, 1] <= 0.5 * height)
        return select_rois(rois, keep)
