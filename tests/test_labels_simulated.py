"""The `simulated` ROI source behaves like an open-set detector, deterministically per sample."""

import pytest
import torch

from uad.classes import CLASSES
from uad.labels import RoiFilter
from uad.labels.simulated import SimulatedDetector

H, W = 90, 160


def many_boxes(n=3000, visible=1.0, side=20.0, token="tok"):
    gen = torch.Generator().manual_seed(1)
    xy = torch.rand(n, 2, generator=gen) * torch.tensor([W - side, H - side])
    return {
        "lidar2img": torch.eye(4).repeat(1, 6, 1, 1),
        "meta": {"token": token, "image_size": (H, W)},
        "gt_boxes_2d": {
            "boxes": torch.cat([xy, xy + side], dim=1),
            "cam": torch.arange(n) % 6,
            "label": torch.full((n,), CLASSES.index("pedestrian")),
            "visible": torch.full((n,), visible),
            "instance": torch.arange(n),
        },
    }


def recall(det, sample, threshold=0.0):
    out = RoiFilter(threshold, rule_filter=False)(det(sample), (H, W))
    return (out["label"] == 1).sum().item() / len(sample["gt_boxes_2d"]["cam"])


def test_deterministic_per_token_and_independent_of_global_rng():
    det = SimulatedDetector()
    torch.manual_seed(0)
    a = det(many_boxes(200))
    torch.manual_seed(123)
    b = det(many_boxes(200))
    c = det(many_boxes(200, token="other"))
    assert all(torch.equal(a[k], b[k]) for k in a)
    assert not torch.equal(a["score"][:50], c["score"][:50])


def test_misses_grow_with_occlusion_and_smallness():
    det = SimulatedDetector(fp_per_camera=0.0)
    clear, hidden = recall(det, many_boxes(visible=1.0)), recall(det, many_boxes(visible=0.3))
    large, small = recall(det, many_boxes(side=30.0)), recall(det, many_boxes(side=2.0))
    assert clear > 0.85 and hidden < clear - 0.4
    assert large > small + 0.3


def test_scores_rank_quality_and_thresholds_matter():
    det = SimulatedDetector(fp_per_camera=0.0)
    good = det(many_boxes(visible=1.0, side=30.0))["score"].mean()
    poor = det(many_boxes(visible=0.4, side=6.0))["score"].mean()
    assert good > poor + 0.2
    mid = many_boxes(visible=0.5, side=10.0)  # quality ~0.37: scores around 0.34
    rates = [recall(det, mid, t) for t in (0.30, 0.35, 0.40)]
    assert rates[0] > rates[1] + 0.02 and rates[1] > rates[2] + 0.02


def test_false_positives_score_mostly_below_threshold_and_jitter_scales_with_size():
    det = SimulatedDetector(max_recall=0.0, fp_per_camera=3.0)
    fp = det(many_boxes(10))
    assert len(fp["score"]) > 5 and (fp["score"] < 0.35).float().mean() > 0.7
    exact = SimulatedDetector(max_recall=1.0, small_size=1e-3, fp_per_camera=0.0, jitter=0.05)
    sample = many_boxes(500, side=40.0)
    out = exact(sample)
    error = (out["boxes"] - sample["gt_boxes_2d"]["boxes"][: len(out["boxes"])]).abs()
    assert 0.5 < error.mean() < 4.0  # 0.05 x 40 px = 2 px std, clipped at the image border
    assert (out["boxes"][:, 2:] >= out["boxes"][:, :2]).all()


def test_bad_parameters_are_named():
    with pytest.raises(ValueError, match="max_recall must be in"):
        SimulatedDetector(max_recall=1.5)
