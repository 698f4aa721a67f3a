"""Pretext labels: ROI -> BEV mask -> sector labels, filters, rotation equivariance, pickling.

"Every BEV cell belongs to exactly one sector for theta in {1, 2, 4, 8, 15, 30}" is pinned by
tests/test_geometry.py::test_every_cell_in_exactly_one_sector (the labels use that same partition).
"""

import math
import pickle

import pytest
import torch

from label_rig import box_corners, camera_rig, project_box
from uad.classes import CLASSES, GROUPS
from uad.geometry import BevGrid, SectorPartition, rotate_bev, sector_of_points
from uad.labels import GT2DBoxes, PretextLabeler, RoiFilter, bev_object_mask, rotate_mask, sector_labels

H, W = 90, 160


def rois(boxes, cam, score, label):
    return {
        "boxes": torch.tensor(boxes, dtype=torch.float32).reshape(-1, 4),
        "cam": torch.tensor(cam, dtype=torch.long),
        "score": torch.tensor(score, dtype=torch.float32),
        "label": torch.tensor(label, dtype=torch.long),
    }


@pytest.mark.parametrize("theta", [2, 4, 8])
@pytest.mark.parametrize("where", [(5.0, 15.0, 0), (-12.0, -20.0, 3), (18.0, 6.0, 1)])
def test_single_box_roi_gives_sectors_within_its_angular_extent(theta, where):
    x, y, cam = where
    lidar2img = camera_rig(H, W)
    corners = box_corners(x, y, -0.8, 4.0, 2.0, 1.6, 0.3)
    roi = project_box(corners, lidar2img, cam)
    grid = BevGrid(100, 51.2)
    mask = bev_object_mask(roi[None], torch.tensor([cam]), lidar2img, grid)
    labels = sector_labels(mask, SectorPartition(grid, theta))
    positive = set(labels.nonzero().flatten().tolist())
    centre_sector = int(sector_of_points(torch.tensor([x, y]), theta))
    assert centre_sector in positive
    corner_sectors = sector_of_points(corners[:, :2], theta)
    k = 360 // theta
    lo, hi = int(corner_sectors.min()), int(corner_sectors.max())  # no box straddles the 0-degree line
    allowed = {s % k for s in range(lo - 1, hi + 2)}
    assert positive <= allowed, (positive, allowed)


def test_mask_ignores_points_behind_the_camera():
    lidar2img = camera_rig(H, W)
    grid = BevGrid(50, 51.2)
    whole_image = rois([[0, 0, W, H]], [0], [1.0], [0])
    mask = bev_object_mask(whole_image["boxes"], whole_image["cam"], lidar2img, grid)
    ys = grid.cell_xy()[..., 1]
    assert mask.any() and not mask[ys < 0].any()  # the front camera sees nothing behind the ego
    empty = bev_object_mask(torch.zeros(0, 4), torch.zeros(0, dtype=torch.long), lidar2img, grid)
    assert empty.dtype == torch.uint8 and not empty.any()


def test_mask_of_rotated_scene_is_rotated_mask():
    gen = torch.Generator().manual_seed(0)
    lidar2img = camera_rig(H, W)
    xy0 = torch.rand(12, 2, generator=gen) * torch.tensor([W - 20.0, H - 20.0])
    boxes = torch.cat([xy0, xy0 + 5 + torch.rand(12, 2, generator=gen) * 15], dim=1)
    cam = torch.arange(12) % 6
    grid = BevGrid(60, 51.2)
    mask = bev_object_mask(boxes, cam, lidar2img, grid)
    rot = torch.eye(4)
    rot[:2, :2] = torch.tensor([[0.0, -1.0], [1.0, 0.0]])  # 90 degrees CCW about z
    rotated_cams = lidar2img @ torch.linalg.inv(rot)  # the same cameras, the whole scene turned by 90
    rotated = bev_object_mask(boxes, cam, rotated_cams, grid)
    assert mask.sum() > 20
    assert torch.equal(rotated, rotate_bev(mask, 90))
    assert rotate_mask is rotate_bev


def test_confidence_filter():
    f = RoiFilter(conf_threshold=0.35, rule_filter=False)
    out = f(rois([[0, 0, 5, 5]] * 3, [0, 1, 2], [0.2, 0.35, 0.9], [0, 1, 2]), (H, W))
    assert out["score"].tolist() == pytest.approx([0.35, 0.9])
    assert out["cam"].tolist() == [1, 2]


def test_prompt_filter_without_pedestrian_removes_pedestrian_rois():
    ped = GROUPS.index("pedestrian")
    f = RoiFilter(conf_threshold=None, prompts=["vehicle", "barrier"], rule_filter=False)
    out = f(rois([[0, 0, 5, 5]] * 4, [0, 0, 1, 1], [1.0] * 4, [0, ped, 2, ped]), (H, W))
    assert ped not in out["label"].tolist() and len(out["label"]) == 2
    only_vehicle = RoiFilter(None, prompts=["vehicle"], rule_filter=False)
    assert only_vehicle(rois([[0, 0, 5, 5]] * 3, [0, 0, 0], [1.0] * 3, [0, 1, 2]), (H, W))[
        "label"
    ].tolist() == [0]


def test_unknown_prompt_word_names_it_and_the_known_ones():
    with pytest.raises(ValueError, match=r"unknown prompt word.*'tree'.*vehicle, pedestrian, barrier"):
        RoiFilter(prompts=["vehicle", "tree"])


def test_rule_filter_drops_boxes_over_half_the_image():
    boxes = [[0, 0, W / 2, 10], [0, 0, W / 2 + 1, 10], [0, 0, 10, H / 2 + 1], [10, 10, 30, 30]]
    data = rois(boxes, [0] * 4, [1.0] * 4, [0] * 4)
    kept = RoiFilter(None, rule_filter=True)(data, (H, W))
    assert kept["boxes"].tolist() == [boxes[0], boxes[3]]
    assert len(RoiFilter(None, rule_filter=False)(data, (H, W))["boxes"]) == 4


def gt_sample(lidar2img, boxes, cam, fine_label, visible):
    n = len(cam)
    return {
        "lidar2img": lidar2img[None].repeat(2, 1, 1, 1),  # Q = 2; the labeler uses the last frame
        "meta": {"token": "t0", "image_size": (H, W)},
        "gt_boxes_2d": {
            "boxes": torch.tensor(boxes, dtype=torch.float32).reshape(-1, 4),
            "cam": torch.tensor(cam),
            "label": torch.tensor(fine_label),
            "visible": torch.tensor(visible, dtype=torch.float32),
            "instance": torch.arange(n),
        },
    }


def test_labeler_with_gt2d_maps_fine_classes_to_groups_and_pickles():
    lidar2img = camera_rig(H, W)
    car, ped, cone = (CLASSES.index(c) for c in ("car", "pedestrian", "traffic_cone"))
    boxes = [[60, 40, 80, 60], [10, 30, 20, 60], [100, 50, 110, 60], [0, 0, 150, 80]]
    sample = gt_sample(lidar2img, boxes, [0, 1, 2, 3], [car, ped, cone, car], [1.0, 0.5, 0.05, 1.0])
    labeler = PretextLabeler(GT2DBoxes(min_visible=0.1), bev_size=40, half_range=51.2)
    out = pickle.loads(pickle.dumps(labeler))(sample)
    assert out["rois"]["label"].tolist() == [0, 1]  # cone not visible enough, oversized car ruled out
    assert out["rois"]["score"].tolist() == [1.0, 1.0]
    assert out["bev_mask"].shape == (40, 40) and out["bev_mask"].dtype == torch.uint8
    only_front = bev_object_mask(
        torch.tensor([boxes[0]], dtype=torch.float32), torch.tensor([0]), lidar2img, labeler.grid
    )
    assert (out["bev_mask"] >= only_front).all() and out["bev_mask"].sum() > only_front.sum()


def test_sector_labels_reject_a_mismatched_grid():
    with pytest.raises(ValueError, match="does not match the partition grid 50x50"):
        sector_labels(torch.zeros(40, 40, dtype=torch.uint8), SectorPartition(BevGrid(50, 51.2), 4))


def test_rotated_view_labels_follow_the_rotation():
    grid = BevGrid(50, 51.2)
    part = SectorPartition(grid, 4)
    mask = torch.zeros(50, 50, dtype=torch.uint8)
    mask[40, 30] = 1  # a cell ahead and to the right
    phi = math.degrees(math.atan2(grid.centers()[40], grid.centers()[30]))
    y90 = sector_labels(rotate_mask(mask, 90), part)
    assert y90.nonzero().flatten().tolist() == [int((phi + 90) // 4)]
