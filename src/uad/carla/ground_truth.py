"""The ego car's state from the simulator, in the raw log's frames: what the autopilot collection
records instead of the agent's GNSS / compass estimate.

A collection run may read the simulator (it is not a sensors-track agent), and the exact pose is the
better training target: the leaderboard's GNSS noise (about 0.56 m per fix) filtered as the agent does
still leaves about 0.1 m of error, and the agent's pose is planar. The simulator's transform is exact
and has z, pitch and roll, which matter on the hilly towns (the cameras tilt with the car).

CARLA's frames are left-handed: the world x east, y south, z up; the actor x forward, y right, z up.
Flipping y on both sides, F M F with F = diag(1, -1, 1, 1), turns CARLA's actor -> world matrix into
the raw log's ego (x forward, y left, z up) -> world (x east, y north, z up) pose. The world is then
the agent's (`uad.carla.gnss`: east = CARLA +x, north = CARLA -y, the origin at the geo-reference of
the leaderboard towns), so collected logs and the agent's logs share one frame.
"""

from __future__ import annotations

import numpy as np

from uad.data.poses import matrix_quaternion

FLIP_Y = np.diag([1.0, -1.0, 1.0, 1.0])  # CARLA's left-handed y <-> the raw log's right-handed y


def ego_pose(transform) -> tuple[np.ndarray, np.ndarray]:
    """(translation [3], quaternion [4] w, x, y, z): ego -> world of a `carla.Transform` of the car."""
    matrix = FLIP_Y @ np.asarray(transform.get_matrix(), dtype=np.float64) @ FLIP_Y  # (4, 4)
    return matrix[:3, 3].copy(), matrix_quaternion(matrix[:3, :3])


def forward_speed(velocity, transform) -> float:
    """m/s along the car's heading (negative reversing), as the leaderboard's speedometer reads it."""
    forward = transform.get_forward_vector()
    return float(velocity.x * forward.x + velocity.y * forward.y + velocity.z * forward.z)
