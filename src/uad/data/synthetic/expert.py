"""The ego expert: a route through the town and the kinematics the GT trajectory comes from.

The expert is one more mover of `traffic.step_movers` (same IDM, same corridor test), placed last so
that it yields in crossing conflicts; its route goes straight at about 75 % of the junctions. Its
path is the path of the LiDAR origin; the car body (UniAD's 4.084 m x 1.85 m ego box) is centred
0.5 m ahead of it. What limits its speed at each step is recorded (`traffic.REASONS`), so statistics
can say how often it brakes for an obstacle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uad.data.synthetic.polyline import Path
from uad.data.synthetic.roads import RoadNetwork, Route, random_route
from uad.data.synthetic.traffic import REASONS

EGO_LENGTH, EGO_WIDTH, EGO_CENTER_AHEAD = 4.084, 1.85, 0.5
P_STRAIGHT = 0.7
OBSTACLE_REASONS = tuple(REASONS.index(r) for r in ("vehicle", "pedestrian", "barrier", "stop"))


@dataclass
class EgoPlan:
    route: Route
    v_init: float
    v0: float


def plan_ego(net: RoadNetwork, rng: np.random.Generator, min_length: float = 420.0) -> EgoPlan:
    """Start on a random lane within 80 m of its junction (a 20 s scene covers about 100 m, so this
    keeps junctions in most scenes), desired speed 8.5-12.5 m/s, 20 % of the scenes from rest."""
    lanes = [d for d in net.directed_edges() if Path.from_points(net.lane(*d)).length > 30.0]
    lane = lanes[int(rng.integers(len(lanes)))]
    length = Path.from_points(net.lane(*lane)).length
    p = rng.uniform(max(0.0, length - 80.0), length - 10.0)
    route = random_route(net, rng, lane, p, min_length, P_STRAIGHT)
    v0 = rng.uniform(8.5, 12.5)
    v_init = 0.0 if rng.random() < 0.2 else rng.uniform(0.3, 1.0) * v0
    return EgoPlan(route, v_init, v0)


def ego_kinematics(xy: np.ndarray, yaw: np.ndarray, speed: np.ndarray, dt: float) -> dict:
    """Per-step ego status in its own planning frame (x right, y forward): vx, vy, ax, ay, yaw rate."""
    yaw_rate = np.gradient(np.unwrap(yaw), dt)
    accel = np.gradient(speed, dt)
    return {
        "vx": np.zeros_like(speed),
        "vy": speed,
        "ax": -speed * yaw_rate,  # centripetal: a left turn (yaw rate > 0) accelerates towards -x
        "ay": accel,
        "yaw_rate": yaw_rate,
        "speed": speed,
    }


def braking_for_obstacle(reason: np.ndarray, accel: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """The expert brakes for an obstacle: an obstacle limits it and it decelerates or stands still."""
    return np.isin(reason, OBSTACLE_REASONS) & ((accel < -0.3) | (speed < 0.5))
