"""`simulated` ROI source: GT 2D boxes degraded like an open-set detector (DESIGN.md §5).

The synthetic town has no detector weights, so this source stands in for GroundingDINO with the
error modes that make the confidence-threshold and prompt ablations meaningful:
- misses: a GT box is dropped with probability 1 - max_recall * visible^occlusion_power *
  (1 - exp(-size / small_size)), where size = sqrt(box area) / image height;
- box jitter: each edge moves by a normal of std `jitter` x the box width (x) or height (y);
- a confidence per detected box: score_low + (score_high - score_low) * quality + noise, with quality
  = visible * (1 - exp(-size / small_size)), so large visible objects score high and small occluded
  ones straddle the 0.30 / 0.35 / 0.40 thresholds;
- false positives: Poisson(`fp_per_camera`) random boxes per camera with scores
  fp_score_min + (fp_score_max - fp_score_min) * u^fp_score_power (u uniform), mostly below 0.35.
Deterministic per sample: the generator is seeded from crc32(seed, meta["token"]), never the global RNG.
"""

from __future__ import annotations

import math
import zlib

import torch

from uad.classes import CLASS_GROUP_INDEX, GROUPS


class SimulatedDetector:
    name = "simulated"

    def __init__(
        self,
        seed: int = 0,
        max_recall: float = 0.95,
        occlusion_power: float = 1.0,
        small_size: float = 0.08,
        jitter: float = 0.06,
        score_low: float = 0.15,
        score_high: float = 0.65,
        score_noise: float = 0.1,
        fp_per_camera: float = 1.0,
        fp_score_min: float = 0.05,
        fp_score_max: float = 0.5,
        fp_score_power: float = 2.5,
    ):
        for key, value in (("max_recall", max_recall), ("jitter", jitter), ("score_noise", score_noise)):
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"simulated detector: {key} must be in [0, 1], got {value}")
        if not (small_size > 0 and fp_per_camera >= 0 and fp_score_power > 0):
            raise ValueError(
                f"simulated detector: need small_size > 0, fp_per_camera >= 0, fp_score_power > 0; got "
                f"{small_size}, {fp_per_camera}, {fp_score_power}"
            )
        self.seed = int(seed)
        self.max_recall, self.occlusion_power, self.small_size = max_recall, occlusion_power, small_size
        self.jitter, self.score_low, self.score_high, self.score_noise = (
            jitter,
            score_low,
            score_high,
            score_noise,
        )
        self.fp_per_camera, self.fp_score_min = fp_per_camera, fp_score_min
        self.fp_score_max, self.fp_score_power = fp_score_max, fp_score_power

    def describe(self) -> dict:
        return {"name": self.name, **{k: v for k, v in vars(self).items()}}

    def generator(self, token: str) -> torch.Generator:
        return torch.Generator().manual_seed(zlib.crc32(f"{self.seed}:{token}".encode()))

    def __call__(self, sample: dict) -> dict:
        meta = sample["meta"]
        height, width = (float(s) for s in meta["image_size"])
        num_cams = sample["lidar2img"].shape[-3]
        gen = self.generator(str(meta["token"]))
        gt = sample["gt_boxes_2d"]
        boxes = gt["boxes"].to(torch.float32).reshape(-1, 4)
        n = boxes.shape[0]

        wh = (boxes[:, 2:] - boxes[:, :2]).clamp(min=0)  # (M, 2)
        size = torch.sqrt(wh[:, 0] * wh[:, 1]) / height
        seen = 1.0 - torch.exp(-size / self.small_size)
        visible = gt["visible"].to(torch.float32).clamp(0, 1)
        p_detect = self.max_recall * visible.pow(self.occlusion_power) * seen
        detected = torch.rand(n, generator=gen) < p_detect

        scale = torch.cat([wh, wh], dim=1)  # (M, 4) edge noise proportional to box size
        noisy = boxes + torch.randn(n, 4, generator=gen) * self.jitter * scale
        quality = visible * seen
        score = self.score_low + (self.score_high - self.score_low) * quality
        score = score + self.score_noise * torch.randn(n, generator=gen)
        group = torch.tensor(CLASS_GROUP_INDEX, dtype=torch.long)[gt["label"].long()]

        fp = self.false_positives(gen, num_cams, height, width)
        out = {
            "boxes": torch.cat([noisy[detected], fp["boxes"]]),
            "cam": torch.cat([gt["cam"].long()[detected], fp["cam"]]),
            "score": torch.cat([score[detected], fp["score"]]).clamp(0.01, 0.99),
            "label": torch.cat([group[detected], fp["label"]]),
        }
        return clip_boxes(out, height, width)

    def false_positives(self, gen: torch.Generator, num_cams: int, height: float, width: float) -> dict:
        counts = torch.poisson(torch.full((num_cams,), float(self.fp_per_camera)), generator=gen).long()
        cam = torch.repeat_interleave(torch.arange(num_cams), counts)
        m = cam.numel()
        side = height * torch.exp(torch.empty(m).uniform_(math.log(0.03), math.log(0.3), generator=gen))
        aspect = torch.exp(torch.empty(m).uniform_(math.log(0.5), math.log(2.0), generator=gen))
        wh = torch.stack([side * aspect.sqrt(), side / aspect.sqrt()], dim=1)  # (m, 2)
        centre = torch.rand(m, 2, generator=gen) * torch.tensor([width, height])
        u = torch.rand(m, generator=gen).pow(self.fp_score_power)
        return {
            "boxes": torch.cat([centre - wh / 2, centre + wh / 2], dim=1),
            "cam": cam,
            "score": self.fp_score_min + (self.fp_score_max - self.fp_score_min) * u,
            "label": torch.randint(len(GROUPS), (m,), generator=gen),
        }


def clip_boxes(rois: dict, height: float, width: float) -> dict:
    """Clip ROIs to the image and drop those left with no area."""
    boxes = rois["boxes"].clone()
    boxes[:, 0::2] = boxes[:, 0::2].clamp(0, width)
    boxes[:, 1::2] = boxes[:, 1::2].clamp(0, height)
    # jitter may swap edges of a thin box; reorder so x0 <= x1 and y0 <= y1
    boxes = torch.stack(
        [
            torch.minimum(boxes[:, 0], boxes[:, 2]),
            torch.minimum(boxes[:, 1], boxes[:, 3]),
            torch.maximum(boxes[:, 0], boxes[:, 2]),
            torch.maximum(boxes[:, 1], boxes[:, 3]),
        ],
        dim=1,
    )
    keep = (boxes[:, 2] - boxes[:, 0] > 0.5) & (boxes[:, 3] - boxes[:, 1] > 0.5)
    return {
        "boxes": boxes[keep],
        "cam": rois["cam"][keep],
        "score": rois["score"][keep],
        "label": rois["label"][keep],
    }
