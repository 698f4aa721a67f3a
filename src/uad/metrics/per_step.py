"""Per-step open-loop planning quantities (pure, batched): L2 and the references' collision tests.

Frames (DESIGN.md §2, §7): trajectories [B, T, 2] in the planning frame (x right, y forward, metres),
maps indexed [..., row i <-> y forward, column j <-> x right]. Each function returns the raw per-step
indicators; which steps and samples count (validity, GT-collision exclusion, averaging) is the job of
`uad.metrics.aggregate.aggregate`.
"""

from __future__ import annotations

import torch

from uad.geometry.grid import metric_grid
from uad.metrics import footprints as fp


def l2_per_step(pred: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor) -> torch.Tensor:
    """||pred_t - gt_t|| per step, masked steps 0 -> [B, T].

    Reproduces UniAD `PlanningMetric.compute_L2` (sqrt of the mask-weighted squared error).
    """
    _check_traj(pred, gt, mask)
    return (pred - gt).norm(dim=-1) * (mask > 0)


def collisions_uniad(pred: torch.Tensor, gt: torch.Tensor, occupancy: torch.Tensor) -> dict:
    """UniAD/VAD/ST-P3 collision tests on the 200 x 200 / 0.5 m metric grid.

    Reproduces UniAD `PlanningMetric.evaluate_coll` / `evaluate_single_coll` (identical in VAD):
    `box` = any cell of the unrotated 4.084 x 1.85 m ego box centred 0.5 m ahead of the waypoint is
    occupied (32 cells, shifted by trunc(cell + waypoint / 0.5), clipped to the grid); `point` = the
    cell ((p + 49.75) / 0.5).long() under the waypoint, False when outside the grid (not clipped);
    `gt_box` = the box test on the GT trajectory (steps the protocols exclude). All bool [B, T].
    """
    _check_traj(pred, gt)
    _check_map(occupancy, pred, metric_grid().size, "occupancy")
    occ = occupancy.bool()
    rows, cols = fp.uniad_box_cells(pred)
    gt_rows, gt_cols = fp.uniad_box_cells(gt)
    p_row, p_col, inside = fp.uniad_point_cell(pred)
    return {
        "point": inside & _at(occ, p_row, p_col),
        "box": fp.lookup(occ, rows, cols),
        "gt_box": fp.lookup(occ, gt_rows, gt_cols),
    }


def collisions_bevplanner(pred: torch.Tensor, gt: torch.Tensor, occupancy_fine: torch.Tensor) -> dict:
    """BEV-Planner collision tests on the 1000 x 1000 / 0.1 m grid, same dict as `collisions_uniad`.

    Reproduces BEV-Planner `metric_stp3.PlanningMetric.evaluate_coll(ignore_gt=False)`: the ego box is
    placed 0.5 + 0.985793 m ahead of the waypoint and yawed along the direction from the previous
    waypoint (the origin before step 0); yaw 0 when that step is shorter than 1 m. Its cells are
    rotated about the origin and rounded, shifted by trunc(cell + waypoint / 0.1), clipped to the grid.
    `occupancy_fine` is bool [B, T, 1000, 1000]; a coarser map whose size divides 1000 (e.g. the
    200 x 200 `occupancy`) is read as its nearest-neighbour upsampling, without materialising it.
    """
    _check_traj(pred, gt)
    size = _check_map(occupancy_fine, pred, None, "occupancy_fine")
    occ = occupancy_fine.bool()
    rows, cols = fp.bevplanner_box_cells(pred, size)
    gt_rows, gt_cols = fp.bevplanner_box_cells(gt, size)
    p_row, p_col, inside = fp.bevplanner_point_cell(pred, size)
    return {
        "point": inside & _at(occ, p_row, p_col),
        "box": fp.lookup(occ, rows, cols),
        "gt_box": fp.lookup(occ, gt_rows, gt_cols),
    }


def intersections_bevplanner(pred: torch.Tensor, gt: torch.Tensor, boundary: torch.Tensor) -> dict:
    """BEV-Planner road-boundary intersection: the yawed box test against a static boundary raster.

    Reproduces BEV-Planner's `plan_obj_box_col_plus` (box test against `gt_fut_segmentations_plus`,
    the boundary polylines drawn 1 px wide, repeated for every step). boundary bool [B, 1000, 1000]
    (`drivable_boundary`) -> dict(box=[B, T], gt_box=[B, T]).
    """
    _check_traj(pred, gt)
    if boundary.dim() != 3 or boundary.shape[0] != pred.shape[0] or boundary.shape[1] != boundary.shape[2]:
        raise ValueError(
            f"drivable_boundary must be bool [B, H, H] with B={pred.shape[0]}, got {tuple(boundary.shape)}"
        )
    size = boundary.shape[-1]
    rows, cols = fp.bevplanner_box_cells(pred, size)
    gt_rows, gt_cols = fp.bevplanner_box_cells(gt, size)
    return {
        "box": fp.lookup(boundary.bool(), rows, cols),
        "gt_box": fp.lookup(boundary.bool(), gt_rows, gt_cols),
    }


def _at(occ: torch.Tensor, row: torch.Tensor, col: torch.Tensor) -> torch.Tensor:
    """occ[b, t, row[b, t], col[b, t]] -> [B, T]."""
    return fp.lookup(occ, row[..., None], col[..., None])


def _check_traj(pred: torch.Tensor, gt: torch.Tensor, mask: torch.Tensor | None = None) -> None:
    if pred.dim() != 3 or pred.shape[-1] != 2:
        raise ValueError(f"predicted trajectory must be [B, T, 2], got {tuple(pred.shape)}")
    if gt.shape != pred.shape:
        raise ValueError(f"gt_traj has shape {tuple(gt.shape)}, the prediction {tuple(pred.shape)}")
    if mask is not None and mask.shape != pred.shape[:2]:
        raise ValueError(f"gt_traj_mask has shape {tuple(mask.shape)}, expected {tuple(pred.shape[:2])}")


def _check_map(occ: torch.Tensor, pred: torch.Tensor, size: int | None, key: str) -> int:
    b, t = pred.shape[:2]
    ok = occ.dim() == 4 and tuple(occ.shape[:2]) == (b, t) and occ.shape[2] == occ.shape[3]
    if not ok or (size is not None and occ.shape[-1] != size):
        want = f"[{b}, {t}, {size or 'H'}, {size or 'H'}]"
        raise ValueError(f"{key} must be bool {want}, got {tuple(occ.shape)}")
    return occ.shape[-1]
