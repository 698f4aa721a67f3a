"""Per-keyframe targets from the compact index: queue, ego motion, GT trajectory, boxes, occupancy.

All of DESIGN.md §2: the planning frame is the current LIDAR_TOP frame; ego_motion[q] = the current
frame from frame q (inv(L_cur) @ L_q); gt_traj[t] = the LiDAR origin of keyframe cur + t + 1 in the
current frame, mask 0 past the scene end.
"""

from __future__ import annotations

import numpy as np
import torch

from uad.data.batch import NUM_FUTURE_STEPS, OCCUPANCY_SIZE
from uad.data.nuscenes.boxes import box_corners, boxes_in_plan, footprints, project_boxes
from uad.data.poses import rigid_inverse
from uad.geometry import metric_grid, rasterize_boxes


def queue_frames(k: int, scene_first: int, queue_length: int) -> list[int]:
    """Keyframe ids oldest..current; history before the scene start repeats the earliest frame."""
    return [max(scene_first, k - queue_length + 1 + q) for q in range(queue_length)]


def ego_motion(lidar2global: np.ndarray, frames: list[int], k: int) -> np.ndarray:
    """[Q, 4, 4]: frame q's planning frame -> the current one."""
    return rigid_inverse(lidar2global[k])[None] @ lidar2global[frames]


def future_trajectory(lidar2global: np.ndarray, k: int, scene_end: int) -> tuple[np.ndarray, np.ndarray]:
    """(gt_traj [T, 2], mask [T]) of the next T keyframes' LiDAR origins in the current frame."""
    traj = np.zeros((NUM_FUTURE_STEPS, 2))
    mask = np.zeros(NUM_FUTURE_STEPS)
    global2plan = rigid_inverse(lidar2global[k])
    for t in range(NUM_FUTURE_STEPS):
        f = k + 1 + t
        if f < scene_end:
            traj[t] = (global2plan @ lidar2global[f][:, 3])[:2]
            mask[t] = 1.0
    return traj, mask


def frame_boxes(index: dict, f: int, global2plan: np.ndarray, label_mask=None):
    """Boxes of keyframe f in a planning frame: (boxes7 [M, 7], rot [M, 3, 3], row ids into box_*)."""
    rows = np.arange(index["box_start"][f], index["box_start"][f + 1])
    if label_mask is not None:
        rows = rows[label_mask[index["box_label"][rows]]]
    boxes7, rot = boxes_in_plan(
        index["box_center"][rows], index["box_size"][rows], index["box_rotation"][rows], global2plan
    )
    return boxes7, rot, rows


def occupancy(index: dict, k: int, mask: np.ndarray, metric_mask: np.ndarray) -> torch.Tensor:
    """bool [T, 200, 200]: metric-class footprints of future keyframe t in the current frame."""
    grid = metric_grid()
    occ = torch.zeros(NUM_FUTURE_STEPS, OCCUPANCY_SIZE, OCCUPANCY_SIZE, dtype=torch.bool)
    global2plan = rigid_inverse(index["lidar2global"][k])
    for t in np.flatnonzero(mask):
        boxes7, _, _ = frame_boxes(index, k + 1 + t, global2plan, metric_mask)
        occ[t] = rasterize_boxes(footprints(boxes7), grid)
    return occ


def gt_boxes(index: dict, k: int, lidar2img_now: np.ndarray, image_size) -> tuple[dict, dict]:
    """(gt_boxes_3d, gt_boxes_2d) of keyframe k per the COMMON contract."""
    boxes7, rot, rows = frame_boxes(index, k, rigid_inverse(index["lidar2global"][k]))
    label = torch.from_numpy(index["box_label"][rows]).long()
    instance = torch.from_numpy(index["box_instance"][rows]).long()
    boxes_3d = {
        "boxes": torch.from_numpy(boxes7).float().reshape(-1, 7),
        "label": label,
        "instance": instance,
    }
    box2d, cam, idx = project_boxes(box_corners(boxes7, rot), lidar2img_now, image_size)
    pick = torch.from_numpy(idx).long()
    boxes_2d = {
        "boxes": torch.from_numpy(box2d).float().reshape(-1, 4),
        "cam": torch.from_numpy(cam).long(),
        "label": label[pick],
        "visible": torch.from_numpy(index["box_visible"][rows][idx]).float(),
        "instance": instance[pick],
    }
    return boxes_3d, boxes_2d
