"""Direction-aware learning: rotated views of F_b and the labels that go with them (training only).

A view by r degrees rotates F_b with `rotate_bev`; its labels are rebuilt from the rotated sources,
never rotated as labels: M is rotated and Y_obj recomputed with the same partition, the trajectory
is rotated with `rotate_points`, direction labels come from the rotated trajectory, and the command
is either re-derived from it with the UniAD rule (`rederive`) or kept (`keep`: the command is relative
to the ego's heading, and the rotation turns the ego with the world). Ego velocity and acceleration
rotate as vectors.
"""

from __future__ import annotations

import math

import torch

from uad.geometry import command_from_trajectory, direction_labels, rotate_bev, rotate_points


def rotate_features(bev: torch.Tensor, angle_deg: float) -> torch.Tensor:
    """F_b [B, C, H, W] -> F_b^r (a permutation of cells, exact for multiples of 90 degrees)."""
    return rotate_bev(bev, angle_deg)


def rotate_ego_status(ego_status: torch.Tensor, angle_deg: float) -> torch.Tensor:
    """(vx, vy, ax, ay, yaw_rate, speed) [B, 6]: the two planar vectors rotate, the scalars do not."""
    a = math.radians(angle_deg)
    vel = rotate_points(ego_status[:, 0:2], a)
    acc = rotate_points(ego_status[:, 2:4], a)
    return torch.cat([vel, acc, ego_status[:, 4:]], -1)


def view_targets(
    batch: dict, partition, delta: float, angle_deg: float = 0.0, command_rule: str = "rederive"
) -> dict:
    """Labels of the view rotated by `angle_deg` (0 = the original view, labels as given)."""
    mask = batch["gt_traj_mask"]
    traj = batch["gt_traj"]
    bev_mask = batch.get("bev_mask")  # only needed when L_spat is on
    command = batch["command"]
    if angle_deg:
        traj = rotate_points(traj, math.radians(angle_deg))
        bev_mask = None if bev_mask is None else rotate_bev(bev_mask, angle_deg)
        if command_rule == "rederive":
            command = command_from_trajectory(traj, mask)
    return {
        "y_obj": None if bev_mask is None else partition.labels(bev_mask),
        "gt_traj": traj,
        "gt_traj_mask": mask,
        "direction": direction_labels(traj, delta),
        "command": command,
    }
