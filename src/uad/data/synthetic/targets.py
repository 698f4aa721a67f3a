"""Everything a sample knows besides its pixels, from a simulated scene at one keyframe.

Frames: the planning frame of keyframe k has its origin at the ego's LiDAR, x right, y forward, z up;
a world point p maps to R(pi/2 - yaw_k) (p - ego_k). Boxes are (x, y, z, l, w, h, yaw) with z the box
centre and yaw counter-clockwise from +x (a car ahead driving the same way has yaw = pi / 2).
"""

from __future__ import annotations

import math

import numpy as np
import torch

from uad.classes import metric_class_mask
from uad.data.batch import NUM_FUTURE_STEPS
from uad.data.synthetic.projection import box_corners, image_rects
from uad.data.synthetic.rig import LIDAR_HEIGHT, CameraRig
from uad.data.synthetic.simulation import Scene
from uad.geometry import BevGrid, boundary_outline, metric_grid, rasterize_boxes, rasterize_polygons

BOUNDARY_GRID = BevGrid(1000, 50.0)


def ego_pose(scene: Scene, k: int) -> tuple[float, float, float]:
    """World (x, y, yaw) of the LiDAR origin at keyframe k."""
    step = scene.keyframe_steps[k]
    return float(scene.ego_xy[step, 0]), float(scene.ego_xy[step, 1]), float(scene.ego_yaw[step])


def to_frame(xy: np.ndarray, pose: tuple) -> np.ndarray:
    """World points [..., 2] -> planning frame of `pose`."""
    a = math.pi / 2 - pose[2]
    d = np.asarray(xy, dtype=np.float64) - np.array(pose[:2])
    return np.stack(
        [
            math.cos(a) * d[..., 0] - math.sin(a) * d[..., 1],
            math.sin(a) * d[..., 0] + math.cos(a) * d[..., 1],
        ],
        -1,
    )


def actor_boxes(scene: Scene, k: int, pose: tuple, lidar_height: float = LIDAR_HEIGHT) -> np.ndarray:
    """All actors at keyframe k as boxes [A, 7] in the planning frame of `pose` (its origin
    `lidar_height` above the ground: the rig's LiDAR)."""
    xy = to_frame(scene.actor_xy[k], pose)
    z = -lidar_height + scene.sizes[:, 2:3] / 2
    yaw = scene.actor_yaw[k] + math.pi / 2 - pose[2]
    yaw = np.mod(yaw + math.pi, 2 * math.pi) - math.pi
    return np.concatenate([xy, z, scene.sizes, yaw[:, None]], axis=1)


def building_boxes(scene: Scene, pose: tuple, lidar_height: float = LIDAR_HEIGHT) -> np.ndarray:
    xy = to_frame(scene.buildings[:, :2], pose)
    z = -lidar_height + scene.buildings[:, 2:3]
    return np.concatenate(
        [xy, z, scene.buildings[:, 3:6], (scene.buildings[:, 6] + math.pi / 2 - pose[2])[:, None]], 1
    )


def in_range(boxes: np.ndarray, radius: float) -> np.ndarray:
    return np.flatnonzero(np.hypot(boxes[:, 0], boxes[:, 1]) <= radius)


def trajectory(scene: Scene, k: int) -> tuple[torch.Tensor, torch.Tensor]:
    """GT trajectory [T, 2] (future LiDAR origins at keyframes k+1..k+T) and mask [T]."""
    pose = ego_pose(scene, k)
    traj, mask = np.zeros((NUM_FUTURE_STEPS, 2)), np.zeros(NUM_FUTURE_STEPS)
    for t in range(1, NUM_FUTURE_STEPS + 1):
        if k + t < scene.num_keyframes:
            traj[t - 1] = to_frame(np.array(ego_pose(scene, k + t)[:2]), pose)
            mask[t - 1] = 1.0
    return torch.from_numpy(traj).float(), torch.from_numpy(mask).float()


def ego_motion(scene: Scene, frames: list[int], current: int) -> torch.Tensor:
    """[Q, 4, 4]: frame q's planning frame -> the current one (identity for the current frame)."""
    ref = ego_pose(scene, current)
    out = np.tile(np.eye(4), (len(frames), 1, 1))
    for q, k in enumerate(frames):
        pose = ego_pose(scene, k)
        a = pose[2] - ref[2]
        out[q, :2, :2] = [[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]
        out[q, :2, 3] = to_frame(np.array(pose[:2]), ref)
    return torch.from_numpy(out).float()


def ego_status(scene: Scene, k: int, fields) -> torch.Tensor:
    step = scene.keyframe_steps[k]
    return torch.tensor([float(scene.ego_status[f][step]) for f in fields], dtype=torch.float32)


def occupancy(scene: Scene, k: int, classes: str) -> torch.Tensor:
    """bool [T, 200, 200]: footprints of the metric classes at future keyframe k+t, current frame."""
    pose = ego_pose(scene, k)
    keep = np.asarray(metric_class_mask(classes))[scene.labels]
    grid = metric_grid()
    occ = torch.zeros(NUM_FUTURE_STEPS, grid.size, grid.size, dtype=torch.bool)
    for t in range(1, NUM_FUTURE_STEPS + 1):
        if k + t < scene.num_keyframes:
            boxes = actor_boxes(scene, k + t, pose)[keep]
            boxes = boxes[in_range(boxes, grid.half_range * 1.5 + 10.0)]
            occ[t - 1] = rasterize_boxes(torch.from_numpy(boxes[:, [0, 1, 3, 4, 6]]), grid)
    return occ


def drivable_boundary(scene: Scene, k: int) -> torch.Tensor:
    """bool [1000, 1000]: 1-cell outline of the road area on the 0.1 m grid of the current frame."""
    pose = ego_pose(scene, k)
    reach = BOUNDARY_GRID.half_range * 1.5
    polys = []
    for poly in scene.road_polygons:
        local = to_frame(poly, pose)
        if (local.min(0) < reach).all() and (local.max(0) > -reach).all():
            polys.append(local)
    return boundary_outline(rasterize_polygons(polys, BOUNDARY_GRID))


def boxes_2d(rig: CameraRig, keep: np.ndarray, actor_rows: np.ndarray, rendered, boxes_3d: dict) -> dict:
    """GT 2D boxes of the current frame: every (camera, GT box) whose near-clipped projection is in the
    image, with the visible fraction = pixels where it is the nearest surface / pixels it would cover."""
    rect, in_view = image_rects(
        box_corners(boxes_3d["boxes"].double().numpy()), rig.lidar2cam(), rig.intrinsics(), rig.image_size
    )
    row_of = {int(a): r for r, a in enumerate(actor_rows)}
    rows = torch.tensor([row_of[int(a)] for a in keep], dtype=torch.long)
    cover = rendered.coverage[-1][:, rows].double()  # (N, M)
    seen = rendered.visible[-1][:, rows].double()
    visible = torch.where(cover > 0, seen / cover.clamp(min=1), torch.zeros_like(cover))
    cam, m = np.nonzero(in_view)
    return {
        "boxes": torch.from_numpy(rect[cam, m]).float().reshape(-1, 4),
        "cam": torch.from_numpy(cam).long(),
        "label": boxes_3d["label"][m],
        "visible": visible[cam, m].float(),
        "instance": boxes_3d["instance"][m],
    }
