"""PretextLabeler: a sample -> filtered 2D ROIs and the BEV object mask M (DESIGN.md §5).

Datasets call it after building everything else (in DataLoader workers), so it holds only picklable
state: the ROI source, the filter settings and the BEV grid. Angular labels Y_obj are computed later
from M with the model's own SectorPartition (`uad.labels.sector_labels`), so that rotated views and
the model share one cell -> sector index.
"""

from __future__ import annotations

import torch

from uad.classes import GROUPS
from uad.geometry import BevGrid
from uad.labels.bev_mask import bev_object_mask
from uad.labels.filters import ROI_FIELDS, RoiFilter


class PretextLabeler:
    def __init__(
        self,
        roi_source,
        conf_threshold: float | None = 0.35,
        prompts=GROUPS,
        rule_filter: bool = True,
        bev_size: int = 50,
        half_range: float = 51.2,
        pillar_heights=(-1.0, 0.0, 1.0, 2.0, 3.0),
    ):
        if not callable(roi_source):
            raise TypeError(f"PretextLabeler: roi_source must be callable, got {type(roi_source).__name__}")
        if len(pillar_heights) == 0:
            raise ValueError("PretextLabeler: pillar_heights must hold at least one height")
        self.roi_source = roi_source
        self.filter = RoiFilter(conf_threshold, list(prompts), rule_filter)
        self.grid = BevGrid(int(bev_size), float(half_range))
        self.pillar_heights = tuple(float(h) for h in pillar_heights)

    def __call__(self, sample: dict) -> dict:
        raw = self.roi_source(sample)
        missing = [k for k in ROI_FIELDS if k not in raw]
        if missing:
            raise KeyError(f"ROI source {type(self.roi_source).__name__} returned no fields {missing}")
        rois = self.filter(raw, sample["meta"]["image_size"])
        lidar2img = sample["lidar2img"][-1]  # current frame, (Ncam, 4, 4)
        rois = {
            "boxes": rois["boxes"].to(torch.float32).reshape(-1, 4).cpu(),
            "cam": rois["cam"].to(torch.long).cpu(),
            "score": rois["score"].to(torch.float32).cpu(),
            "label": rois["label"].to(torch.long).cpu(),
        }
        mask = bev_object_mask(rois["boxes"], rois["cam"], lidar2img, self.grid, self.pillar_heights)
        return {"rois": rois, "bev_mask": mask.cpu()}
