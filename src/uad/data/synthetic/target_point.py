"""The route's target point: where the global plan goes next, as a non-camera input (off by default).

The CARLA leaderboard hands every agent its route; TransFuser, TCP and LBC read the next route point
as a "target point" in the ego frame, which says which way a junction is taken and where the lane
goes. The town's equivalent: the point of the route's centre path `distance` metres of arc length
ahead of the ego's own position on it, in the planning frame (x right, y forward, metres). The ego's
position on the route is its nearest path point, searched forward from the last match as the
closed-loop tracker does (`uad.closed_loop.tracker`), so a disturbed ego off the route is handed the
point where the route goes: the way back. Beyond the route's end the point stays at the end.
"""

from __future__ import annotations

import numpy as np
import torch

from uad.data.synthetic.roads import Route
from uad.data.synthetic.targets import to_frame

DEFAULT_DISTANCE = 20.0  # m of route arc length ahead (`data.dataset.target_point`, `sim.target_distance`)


def route_target(route: Route, s: float, pose: tuple, distance: float) -> torch.Tensor:
    """[2] float32: the route point at arc length s + distance in the planning frame of `pose`."""
    xy, _ = route.path.at(float(s) + float(distance))
    return torch.from_numpy(to_frame(xy, pose)).float()


def scene_target(scene, step: int, distance: float) -> torch.Tensor:
    """[2]: the target point of a simulated or driven scene at step `step` of its `ego_xy`: a drive's
    arc length is its tracker's (`Scene.route_s`), a clean scene's is found once along its whole path
    and kept on the scene (the ego is on the route there, so the two searches agree)."""
    from uad.closed_loop.command import arc_positions

    if scene.route_s is None:
        scene.route_s = arc_positions(scene.route, scene.ego_xy)
    s = scene.route_s[step]
    pose = (float(scene.ego_xy[step, 0]), float(scene.ego_xy[step, 1]), float(scene.ego_yaw[step]))
    return route_target(scene.route, s, pose, distance)


def check_distance(value, where: str) -> float | None:
    """A target-point option: null (off) or a distance > 0 in metres."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value) or value <= 0:
        raise ValueError(
            f"{where}: target_point must be null (off) or a distance > 0 in metres, got {value!r}"
        )
    return float(value)
