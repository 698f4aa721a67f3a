"""Hand-computed cases for the reference footprint tests and the three protocols."""

import math

import numpy as np
import pytest
import torch

from uad.metrics import (
    aggregate,
    collisions_bevplanner,
    collisions_uniad,
    intersections_bevplanner,
    l2_per_step,
    upsample_occupancy,
)
from uad.metrics.footprints import bevplanner_yaw

T = 6
STRAIGHT = torch.stack([torch.zeros(T), 2.0 * torch.arange(1, T + 1)], -1)  # (0, 2) .. (0, 12)


def empty_occ(b=1, size=200):
    return torch.zeros(b, T, size, size, dtype=torch.bool)


def cell(x, y):
    """Metric-grid (row, col) whose 0.5 m cell contains (x, y)."""
    return int(math.floor((y + 50) / 0.5)), int(math.floor((x + 50) / 0.5))


def test_uniad_footprint_box_ahead_pred_hits_gt_avoids():
    pred = STRAIGHT[None].clone()
    gt = pred.clone()
    gt[..., 0] = 5.0  # GT passes 5 m to the right
    occ = empty_occ()
    occ[0, 3, 115, 99] = (
        True  # under the step-3 waypoint (0, 8): row trunc(57.75 / 0.5), col trunc(49.75 / 0.5)
    )
    out = collisions_uniad(pred, gt, occ)
    assert out["box"][0].tolist() == [False, False, False, True, False, False]
    assert out["point"][0].tolist() == [False, False, False, True, False, False]
    assert not out["gt_box"].any()
    mask = torch.ones(1, T)
    l2 = l2_per_step(pred, gt, mask)
    noavg = aggregate(l2, out, mask, "uniad")
    assert (noavg["col_1s"], noavg["col_2s"], noavg["col_3s"]) == (0.0, 100.0, 0.0)
    assert noavg["col_avg"] == pytest.approx(100 / 3)
    assert noavg["l2_avg"] == 5.0
    temavg = aggregate(l2, out, mask, "temavg")
    assert (temavg["col_1s"], temavg["col_2s"]) == (0.0, 25.0)  # mean of steps 1..4: 1 / 4
    assert temavg["col_3s"] == pytest.approx(100 / 6)


def test_uniad_point_and_box_differ():
    pred = STRAIGHT[None].clone()
    occ = empty_occ()
    occ[0, 3, 120, 101] = True  # the footprint's front-left cell at (0, 8): rows 113..120, cols 98..101
    out = collisions_uniad(pred, pred + 10.0, occ)
    assert out["box"][0, 3] and not out["point"][0, 3]
    occ[0, 3, 121, 101] = True  # one row beyond the box is not counted alone
    occ[0, 3, 120, 101] = False
    assert not collisions_uniad(pred, pred + 10.0, occ)["box"].any()


def test_uniad_shift_truncates_sum_and_clips_to_the_grid():
    occ = empty_occ()
    occ[0, 0, 96, 100] = True  # one row behind the origin footprint (rows 97..104)
    pred = torch.zeros(1, T, 2)
    pred[0, 0, 1] = -0.3  # trunc(97 - 0.6) = 96: the reference truncates cell + shift, not the shift
    assert collisions_uniad(pred, pred, occ)["gt_box"][0, 0]
    pred[0, 0, 1] = 0.0
    assert not collisions_uniad(pred, pred, occ)["gt_box"][0, 0]
    # far outside the grid the footprint piles onto the border column; the point test stays False
    occ = empty_occ()
    occ[0, 1, 100, 199] = True
    pred = torch.zeros(1, T, 2)
    pred[0, 1] = torch.tensor([60.0, 0.0])
    out = collisions_uniad(pred, torch.zeros(1, T, 2), occ)
    assert out["box"][0, 1] and not out["point"][0, 1]


def test_gt_collision_is_excluded_in_every_protocol():
    pred = STRAIGHT[None].clone()
    gt = pred.clone()
    gt[..., 0] = 0.4  # GT drives into the same obstacle
    occ = empty_occ()
    occ[0, 2, 111:113, 98:102] = True  # around (0, 6)
    out = collisions_uniad(pred, gt, occ)
    assert out["box"][0, 2] and out["gt_box"][0, 2] and out["point"][0, 2]
    mask = torch.ones(1, T)
    l2 = l2_per_step(pred, gt, mask)
    for protocol in ("uniad", "temavg"):
        res = aggregate(l2, out, mask, protocol)
        assert res["col_avg"] == 0.0 and res["col_point_avg"] == 0.0
    fine = collisions_bevplanner(pred, gt, occ)
    assert fine["box"][0, 2] and fine["gt_box"][0, 2]
    assert aggregate(l2, fine, mask, "bevplanner")["col_avg"] == 0.0


def test_masked_steps_noavg_counts_all_samples_temavg_drops_partial_futures():
    gt = STRAIGHT[None].repeat(2, 1, 1)
    steps = torch.arange(1, T + 1, dtype=torch.float32)
    pred = gt.clone()
    pred[..., 0] += steps  # L2 at step t = t
    mask = torch.ones(2, T)
    mask[1, 4:] = 0  # sample 1: its last second is unknown (scene ends)
    l2 = l2_per_step(pred, gt, mask)
    assert l2[1].tolist() == [1, 2, 3, 4, 0, 0]
    occ = empty_occ(2)
    occ[(1, 1, *cell(2.0, 4.0))] = True  # sample 1 hits something at step 2 (a valid step)
    cols = collisions_uniad(pred, gt, occ)
    assert cols["box"][1, 1]
    noavg = aggregate(l2, cols, mask, "uniad")
    assert (noavg["l2_1s"], noavg["l2_2s"], noavg["l2_3s"], noavg["l2_avg"]) == (2.0, 4.0, 3.0, 3.0)
    assert (noavg["col_1s"], noavg["col_2s"], noavg["n"]) == (50.0, 0.0, 2.0)
    temavg = aggregate(l2, cols, mask, "temavg")  # only sample 0: mean of 1..2T
    assert (temavg["l2_1s"], temavg["l2_2s"], temavg["l2_3s"], temavg["n"]) == (1.5, 2.5, 3.5, 1.0)
    assert temavg["col_avg"] == 0.0
    bev = aggregate(l2, collisions_bevplanner(pred, gt, occ), mask, "bevplanner")
    assert (bev["l2_1s"], bev["l2_3s"], bev["n"]) == (1.5, 3.5, 1.0)
    none_valid = aggregate(l2[1:], {k: v[1:] for k, v in cols.items()}, mask[1:], "temavg")
    assert math.isnan(none_valid["l2_1s"]) and none_valid["n"] == 0.0


def test_bevplanner_any_collision_by_horizon():
    pred = STRAIGHT[None].clone()
    gt = pred + torch.tensor([6.0, 0.0])
    occ = empty_occ()
    occ[0, 3, 121, 99:101] = True  # y in [10.5, 11]: ahead of (0, 8), BEV-Planner's box reaches 8 + 3.53 m
    cols = collisions_bevplanner(pred, gt, occ)
    assert cols["box"][0].tolist() == [False, False, False, True, False, False]
    res = aggregate(l2_per_step(pred, gt, torch.ones(1, T)), cols, torch.ones(1, T), "bevplanner")
    assert (res["col_1s"], res["col_2s"], res["col_3s"]) == (0.0, 100.0, 100.0)
    assert res["l2_avg"] == 6.0
    # the same cell is outside the UniAD box (0.5 m offset reaches 8 + 2.54 m)
    assert not collisions_uniad(pred, gt, occ)["box"].any()


def test_bevplanner_yaw_rule():
    traj = torch.tensor([[[-2.0, 0.0], [-2.3, 0.3], [-2.3, 2.3], [0.0, 2.3], [0.0, 2.3], [1.5, 3.8]]])
    yaw = bevplanner_yaw(traj)[0]
    # first step measured from the origin: 2 m to the left = +90 deg in the ego frame (x fwd, y left)
    assert yaw[0].item() == pytest.approx(math.pi / 2)
    assert yaw[1].item() == 0.0  # a 0.42 m step keeps yaw 0 (not the previous heading)
    assert yaw[2].item() == pytest.approx(0.0)  # 2 m forward
    assert yaw[3].item() == pytest.approx(-math.pi / 2)  # 2.3 m to the right
    assert yaw[4].item() == 0.0  # standing still
    assert yaw[5].item() == pytest.approx(-math.pi / 4)  # 1.5 m right, 1.5 m forward


def test_bevplanner_box_follows_a_90_degree_left_turn():
    pred = torch.tensor([[[0.0, 2.0], [0.0, 4.0], [-2.0, 4.0], [-4.0, 4.0], [-6.0, 4.0], [-8.0, 4.0]]])
    fine = torch.zeros(1, T, 1000, 1000, dtype=torch.bool)
    # step 3 heads along -x (left): the box spans x in [-4 - 3.53, -4 + 0.56], y in 4 +- 0.925
    fine[0, 3, 540, 429] = True  # centre (x, y) = (-7.05, 4.05): inside the yawed box only
    fine[0, 4, 565, 440] = True  # centre (-5.95, 6.55): ahead in +y, where an unyawed box would be
    fine[0, 3, 540, 489] = True  # centre (-1.05, 4.05): where a box yawed the wrong way would reach
    hits = collisions_bevplanner(pred, pred + 20.0, fine)["box"][0]
    assert hits.tolist() == [False, False, False, True, False, False]
    fine[0, 3, 540, 429] = False
    assert not collisions_bevplanner(pred, pred + 20.0, fine)["box"].any()


def test_bevplanner_short_steps_keep_the_box_forward():
    pred = torch.stack([-0.5 * torch.arange(1, T + 1), torch.zeros(T)], -1)[None]  # 0.5 m steps left
    fine = torch.zeros(1, T, 1000, 1000, dtype=torch.bool)
    fine[0, 2, 520, 485] = True  # (x, y) = (-1.45, 2.05): 2 m ahead of the step-2 waypoint (-1.5, 0)
    assert collisions_bevplanner(pred, pred + 20.0, fine)["box"][0, 2]


def _literal_bevplanner_box(traj_fl: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """Loop transcription of BEV-Planner's box test in its own frame (f fwd, l left), seg[t, l, f]."""
    dx, bx, n = 0.1, -49.95, 1000
    idx = np.arange(n)
    centres = bx + dx * idx
    f_cells = idx[np.abs(centres - 1.485793) <= 4.084 / 2]
    l_cells = idx[np.abs(centres) <= 1.85 / 2]
    rc = np.array([(f, l) for f in f_cells for l in l_cells], dtype=np.float64) - 499.5
    out, prev = [], np.zeros(2)
    for t in range(len(traj_fl)):
        delta = traj_fl[t] - prev
        prev = traj_fl[t]
        a = 0.0 if np.linalg.norm(delta) < 1 else np.arctan2(delta[1], delta[0])
        rot = np.stack(
            [rc[:, 0] * np.cos(a) - rc[:, 1] * np.sin(a), rc[:, 0] * np.sin(a) + rc[:, 1] * np.cos(a)], 1
        )
        shift = (traj_fl[t].astype(np.float32) / np.float32(dx)).astype(np.float64)
        cells = np.clip((shift + np.round(rot + 499.5)).astype(np.int32), 0, n - 1)
        out.append(bool(seg[t, cells[:, 1], cells[:, 0]].any()))
    return np.array(out)


def test_bevplanner_matches_a_literal_transcription_in_its_own_frame():
    g = torch.Generator().manual_seed(3)
    occ = torch.rand(4, T, 200, 200, generator=g) > 0.995
    pred = torch.cumsum(torch.randn(4, T, 2, generator=g) * 2.0 + torch.tensor([0.0, 2.0]), dim=1)
    got = collisions_bevplanner(pred, pred, occ)["box"]
    fine = upsample_occupancy(occ).numpy()  # ours [t, row f, col x] -> theirs [t, l, f]
    for b in range(4):
        seg = np.flip(fine[b], axis=2).transpose(0, 2, 1)
        traj_fl = np.stack([pred[b, :, 1].numpy(), -pred[b, :, 0].numpy()], 1).astype(np.float64)
        assert got[b].tolist() == _literal_bevplanner_box(traj_fl, seg).tolist()
    assert got.any() and not got.all()


def test_coarse_map_reads_as_its_upsampling():
    g = torch.Generator().manual_seed(0)
    occ = torch.rand(2, T, 200, 200, generator=g) > 0.99
    pred = torch.randn(2, T, 2, generator=g) * 8
    a = collisions_bevplanner(pred, pred.flip(1), occ)
    b = collisions_bevplanner(pred, pred.flip(1), upsample_occupancy(occ))
    assert all(torch.equal(a[k], b[k]) for k in a)


def test_intersection_excludes_steps_where_the_gt_crosses():
    pred = STRAIGHT[None].clone()
    gt = pred.clone()
    gt[..., 0] = -3.0
    boundary = torch.zeros(1, 1000, 1000, dtype=torch.bool)
    boundary[0, :, 512] = True  # a kerb line at x = +1.25 m
    boundary[0, :, 470] = True  # and one at x = -2.95 m that the GT crosses at every step
    pred[0, 4, 0] = 0.5  # the prediction drifts onto the right kerb at step 5 only
    out = intersections_bevplanner(pred, gt, boundary)
    assert out["box"][0].tolist() == [False] * 4 + [True, False]
    assert out["gt_box"].all()
    res = aggregate(
        l2_per_step(pred, gt, torch.ones(1, T)),
        collisions_bevplanner(pred, gt, empty_occ()),
        torch.ones(1, T),
        "bevplanner",
        out,
    )
    assert res["int_avg"] == 0.0  # excluded: the GT itself crosses
    gt[..., 0] = -8.0
    out = intersections_bevplanner(pred, gt, boundary)
    res = aggregate(
        l2_per_step(pred, gt, torch.ones(1, T)),
        collisions_bevplanner(pred, gt, empty_occ()),
        torch.ones(1, T),
        "bevplanner",
        out,
    )
    assert (res["int_1s"], res["int_2s"], res["int_3s"]) == (0.0, 0.0, 100.0)


def test_bad_inputs_name_the_key():
    pred = STRAIGHT[None]
    with pytest.raises(ValueError, match="occupancy must be bool"):
        collisions_uniad(pred, pred, torch.zeros(1, T, 100, 100, dtype=torch.bool))
    with pytest.raises(ValueError, match="gt_traj_mask has shape"):
        l2_per_step(pred, pred, torch.ones(1, 5))
    with pytest.raises(ValueError, match="unknown planning protocol 'vad'"):
        aggregate(torch.zeros(1, T), collisions_uniad(pred, pred, empty_occ()), torch.ones(1, T), "vad")
    with pytest.raises(ValueError, match="need >= 6 future steps"):
        short = pred[:, :4]
        aggregate(
            torch.zeros(1, 4), collisions_uniad(short, short, empty_occ()[:, :4]), torch.ones(1, 4), "uniad"
        )


def test_occupancy_from_boxes_selects_metric_classes():
    from uad.classes import class_index
    from uad.metrics import boundary_from_polygons, occupancy_from_boxes

    car = torch.tensor([[0.0, 8.0, 0.0, 4.0, 2.0, 1.5, math.pi / 2]])  # heading forward: 2 m wide in x
    ped = torch.tensor([[5.0, 5.0, 0.0, 0.6, 0.6, 1.7, 0.0]])
    boxes = [torch.cat([car, ped]), None] + [torch.zeros(0, 7)] * 4
    labels = [torch.tensor([class_index("car"), class_index("pedestrian")]), None] + [
        torch.zeros(0, dtype=torch.long)
    ] * 4
    occ = occupancy_from_boxes(boxes, labels)
    assert occ.shape == (6, 200, 200) and occ[1:].sum() == 0
    assert occ[0].sum() == 4 * 8  # 2 m x 4 m at 0.5 m: 4 columns, 8 rows
    assert occ[0, 115, 99] and not occ[(0, *cell(5.0, 5.0))]
    both = occupancy_from_boxes(boxes, labels, classes="vehicle+pedestrian")
    assert both[(0, *cell(5.0, 5.0))]
    with pytest.raises(ValueError, match="labels must index CLASSES"):
        occupancy_from_boxes([car], [torch.tensor([42])])
    square = [torch.tensor([[-10.0, -10.0], [10.0, -10.0], [10.0, 10.0], [-10.0, 10.0]])]
    outline = boundary_from_polygons(square)
    edges = outline[500].nonzero().flatten().tolist()  # PIL fills to within one 0.1 m cell of x = +-10 m
    assert outline.shape == (1000, 1000) and len(edges) == 2
    assert abs(edges[0] - 399.5) <= 1 and abs(edges[1] - 599.5) <= 1
