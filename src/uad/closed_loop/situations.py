"""Situations ego state cannot foresee: where the expert's next 3 s depart from its current motion.

A planner that reads only ego state (speed, acceleration, yaw rate) can at best extrapolate them. The
expert departs from that extrapolation when something it sees makes it brake, stop, start or turn:
a pedestrian stepping out, a leader braking, a narrowing, a junction. `departs` flags a sample whose
expert future leaves the constant-turn-rate-and-acceleration (CTRA) extrapolation of its current
state by more than `DEPARTURE` metres at any valid future step (2 m: the UniAD command threshold, the
scale at which a plan counts as a different manoeuvre). The same test serves the open-loop splits
(`scripts/data_stats.py`) and the closed-loop routes (the expert's ticks), so their rates compare.
"""

from __future__ import annotations

import numpy as np

from uad.data.batch import EGO_STATUS_FIELDS

DEPARTURE = 2.0  # m


def extrapolate(speed, accel, yaw_rate, steps: int = 6, dt: float = 0.5, substeps: int = 10) -> np.ndarray:
    """CTRA extrapolation [..., steps, 2] in the planning frame (x right, y forward): speed + accel * t
    (never below 0), heading turning at yaw_rate (counter-clockwise > 0, towards -x)."""
    speed, accel, yaw_rate = (np.asarray(v, dtype=np.float64) for v in (speed, accel, yaw_rate))
    h = dt / substeps
    x, y, out = np.zeros_like(speed), np.zeros_like(speed), []
    for k in range(steps * substeps):
        t = (k + 0.5) * h  # midpoint rule
        v = np.maximum(speed + accel * t, 0.0)
        theta = yaw_rate * t
        x, y = x - v * np.sin(theta) * h, y + v * np.cos(theta) * h
        if (k + 1) % substeps == 0:
            out.append(np.stack([x, y], -1))
    return np.stack(out, -2)


def departure(ego_status: np.ndarray, future: np.ndarray, mask: np.ndarray | None = None) -> np.ndarray:
    """Largest distance [S] between the expert's future [S, T, 2] (valid steps of mask [S, T]) and the
    extrapolation of ego_status [S, 6] (`EGO_STATUS_FIELDS` layout); 0 without a valid step."""
    status = np.asarray(ego_status, dtype=np.float64)
    f = {name: status[:, i] for i, name in enumerate(EGO_STATUS_FIELDS)}
    guess = extrapolate(f["speed"], f["ay"], f["yaw_rate"], steps=future.shape[1])
    err = np.linalg.norm(np.asarray(future, dtype=np.float64) - guess, axis=-1)  # (S, T)
    if mask is not None:
        err = np.where(np.asarray(mask) > 0, err, 0.0)
    return err.max(1)


def departs(
    ego_status: np.ndarray, future: np.ndarray, mask=None, threshold: float = DEPARTURE
) -> np.ndarray:
    """bool [S]: the expert's next 3 s depart from what its current state foretells."""
    return departure(ego_status, future, mask) > threshold


def route_situations(world, start: float, length: float) -> dict:
    """What the route holds that calls for seeing, between arc lengths start and start + length:
    leaders on the ego's path (and how many will stop), pedestrians that will cross one of its roads,
    road works (cones / barriers within 3 m of the path) and parked vehicles beside it."""
    from uad.classes import CLASS_TO_GROUP

    path = world.route.path
    lo, hi = int(start / path.step), int((start + length) / path.step) + 1
    points = path.points[lo:hi]
    ego_row = world.movers.points[-1]
    leaders = [i for i in range(len(world.v_ids)) if np.array_equal(world.movers.points[i], ego_row)]
    edges = {lane[2] for a, b, lane in world.route.lanes if b > start and a < start + length}
    crossing = 0
    for w in world.walkers.walkers:
        if np.isfinite(w.t_cross) and any(np.array_equal(w.base.points, _centre(world, e)) for e in edges):
            crossing += 1

    def near(ids, radius):
        xy = world.static_xy[np.isin(world.s_ids, ids)]
        if not len(xy) or not len(points):
            return 0
        d = np.sqrt(((xy[:, None] - points[None]) ** 2).sum(-1)).min(1)
        return int((d < radius).sum())

    groups = np.array([CLASS_TO_GROUP[world.names[a]] for a in world.s_ids], dtype=object)
    return {
        "leaders": len(leaders),
        "leaders_that_stop": int(sum(np.isfinite(world.movers.stop_s[i]) for i in leaders)),
        "crossing_pedestrians": crossing,
        "road_works": near(world.s_ids[groups == "barrier"], 3.0),
        "parked_vehicles": near(world.s_ids[groups == "vehicle"], 4.0),
    }


def _centre(world, edge: int) -> np.ndarray:
    from uad.data.synthetic.polyline import Path

    u, v = world.network.edges[edge]
    return Path.from_points(world.network.centerline(u, v, edge)).points
