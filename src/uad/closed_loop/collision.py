"""Which actors the ego's body touches: oriented-box overlap (separating axes), vectorised over actors.

Every actor is a footprint (centre, length, width, yaw) on the ground; so are the buildings. The
class of what was hit decides the leaderboard penalty: pedestrians, vehicles (moving or parked:
CARLA counts any vehicle actor as a vehicle) and static objects (barriers, cones, buildings).
"""

from __future__ import annotations

import numpy as np

from uad.classes import CLASS_TO_GROUP

GROUP_KIND = {
    "pedestrian": "collision_pedestrian",
    "vehicle": "collision_vehicle",
    "barrier": "collision_static",
}


def boxes_overlap(box: np.ndarray, others: np.ndarray) -> np.ndarray:
    """box [5] and others [N, 5] as (x, y, length, width, yaw) -> bool [N]: the footprints overlap
    (touching counts), by the four separating axes of two rectangles."""
    others = np.asarray(others, dtype=np.float64).reshape(-1, 5)
    d = others[:, :2] - box[:2]  # (N, 2)
    axes_a = np.array([[np.cos(box[4]), np.sin(box[4])], [-np.sin(box[4]), np.cos(box[4])]])  # (2, 2)
    c, s = np.cos(others[:, 4]), np.sin(others[:, 4])
    axes_b = np.stack([np.stack([c, s], 1), np.stack([-s, c], 1)], 1)  # (N, 2, 2)
    separated = np.zeros(len(others), dtype=bool)
    for k in range(4):
        u = np.broadcast_to(axes_a[k], (len(others), 2)) if k < 2 else axes_b[:, k - 2]  # (N, 2)
        r_a = 0.5 * box[2] * np.abs(u @ axes_a[0]) + 0.5 * box[3] * np.abs(u @ axes_a[1])
        r_b = 0.5 * others[:, 2] * np.abs((axes_b[:, 0] * u).sum(1)) + 0.5 * others[:, 3] * np.abs(
            (axes_b[:, 1] * u).sum(1)
        )
        separated |= np.abs((d * u).sum(1)) > r_a + r_b
    return ~separated


def contacts(world, reach: float = 30.0) -> list[tuple[str, int, str, str]]:
    """What the ego touches now: (key, actor id, class, infraction kind) per actor; buildings have
    id -1 - building index and class "building"."""
    ego = world.ego_box()
    xy, yaw, _ = world.actor_state()
    boxes = np.concatenate([xy, world.sizes[:, :2], yaw[:, None]], 1)  # (A, 5)
    near = np.flatnonzero(np.hypot(*(xy - ego[:2]).T) < reach)
    out = []
    for a in near[boxes_overlap(ego, boxes[near])]:
        name = world.names[a]
        out.append((f"actor{a}", int(a), name, GROUP_KIND[CLASS_TO_GROUP[name]]))
    b = world.buildings  # (B, 7): x, y, z, l, w, h, yaw
    if len(b):
        near = np.flatnonzero(np.hypot(*(b[:, :2] - ego[:2]).T) < reach + 0.5 * b[:, 3:5].max(1))
        for k in near[boxes_overlap(ego, b[near][:, [0, 1, 3, 4, 6]])]:
            out.append((f"building{k}", -1 - int(k), "building", "collision_static"))
    return out
