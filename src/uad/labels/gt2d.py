"""`gt2d` ROI source: the ground-truth 2D boxes as ROIs (the paper's "GT boxes" ablation, appendix).

The boxes are the projected GT 3D boxes that the data sources put in `sample["gt_boxes_2d"]`; every
ROI gets score 1.0 and its class group as label, so only the prompt and rule filters act on it.
"""

from __future__ import annotations

import torch

from uad.classes import CLASS_GROUP_INDEX


class GT2DBoxes:
    """ROIs from `sample["gt_boxes_2d"]`, keeping boxes whose visible fraction is >= `min_visible`."""

    name = "gt2d"

    def __init__(self, min_visible: float = 0.0):
        if not 0.0 <= min_visible <= 1.0:
            raise ValueError(f"gt2d: min_visible must be in [0, 1], got {min_visible}")
        self.min_visible = float(min_visible)

    def describe(self) -> dict:
        return {"name": self.name, "min_visible": self.min_visible}

    def __call__(self, sample: dict) -> dict:
        if "gt_boxes_2d" not in sample:
            raise KeyError("gt2d ROI source: the sample has no 'gt_boxes_2d' (this data source has no 2D GT)")
        gt = sample["gt_boxes_2d"]
        keep = gt["visible"] >= self.min_visible
        group = torch.tensor(CLASS_GROUP_INDEX, dtype=torch.long)
        boxes = gt["boxes"][keep].to(torch.float32)
        return {
            "boxes": boxes.reshape(-1, 4),
            "cam": gt["cam"][keep].to(torch.long),
            "score": torch.ones(boxes.shape[0], dtype=torch.float32),
            "label": group[gt["label"][keep].long()],
        }
