"""Pretext labels without 3D annotation: ROI sources, filters, the BEV object mask M, Y_obj (DESIGN §5).

ROI sources (config group `detector/`): `gt2d.GT2DBoxes`, `simulated.SimulatedDetector`,
`grounding_dino.GroundingDinoRois`, `cached.CachedRois`. Each is `roi_source(sample) -> dict(boxes,
cam, score, label)` before filtering; `PretextLabeler` filters and builds M.
"""

from uad.labels.angular import rotate_mask, rotated_sector_labels, sector_labels
from uad.labels.bev_mask import bev_object_mask, pillar_points
from uad.labels.cache import RoiCache, RoiCacheError
from uad.labels.cached import CachedRois
from uad.labels.filters import RoiFilter, prompt_groups
from uad.labels.grounding_dino import GroundingDinoRois
from uad.labels.gt2d import GT2DBoxes
from uad.labels.labeler import PretextLabeler
from uad.labels.simulated import SimulatedDetector

__all__ = [
    "CachedRois",
    "GT2DBoxes",
    "GroundingDinoRois",
    "PretextLabeler",
    "RoiCache",
    "RoiCacheError",
    "RoiFilter",
    "SimulatedDetector",
    "bev_object_mask",
    "pillar_points",
    "prompt_groups",
    "rotate_mask",
    "rotated_sector_labels",
    "sector_labels",
]
