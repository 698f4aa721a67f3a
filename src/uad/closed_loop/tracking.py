"""How well the controller follows a plan on the bicycle model, as closed loop uses it (DESIGN.md §11).

A planner's plans stand in for one time-parametrised reference: 4 -> 9 m/s in 5 s along +y, a left
arc of radius 15 m, then west; with `stop` it brakes at 2.5 m/s^2 from t = 10 s to a standstill.
Every 0.5 s (2 Hz, as UAD plans) the plan is the reference's next 6 x 0.5 s; the controller runs at
10 Hz on the plan re-expressed in the current frame. `track_reference` returns the errors that
docs/closed_loop.md quotes (`scripts/controller_tracking.py` prints them) and tests/test_closed_loop.py
bounds, so the quoted figures and the tested ones come from one scenario.
"""

from __future__ import annotations

import math

import numpy as np

from uad.closed_loop.controller import TrajectoryController
from uad.closed_loop.vehicle import BicycleModel
from uad.data.synthetic.targets import to_frame

V0, V1, ACCEL_TIME = 4.0, 9.0, 5.0  # m/s, m/s, s: the reference's speed-up
RADIUS, STRAIGHT = 15.0, 30.0  # m: the left arc and the straight before it
STOP_START, STOP_DECEL = 10.0, 2.5  # s, m/s^2: the stop variant's braking
DURATION = 25.0  # s driven: the arc, the straight after it and (stop) the standstill


def reference(t, stop: bool = False) -> np.ndarray:
    """Where the reference is at times t (s): world xy [..., 2], starting at the origin heading +y."""
    t = np.asarray(t, dtype=np.float64)
    s_accel = V0 * ACCEL_TIME + 0.5 * (V1 - V0) * ACCEL_TIME
    s = np.where(
        t < ACCEL_TIME, V0 * t + 0.5 * (V1 - V0) / ACCEL_TIME * t**2, s_accel + V1 * (t - ACCEL_TIME)
    )
    if stop:
        tb = np.clip(t - STOP_START, 0.0, V1 / STOP_DECEL)
        s_brake = s_accel + V1 * (STOP_START - ACCEL_TIME)
        s = np.where(t > STOP_START, s_brake + V1 * tb - 0.5 * STOP_DECEL * tb**2, s)
    u = np.clip((s - STRAIGHT) / RADIUS, 0.0, math.pi / 2)
    x = np.where(s < STRAIGHT, 0.0, -RADIUS + RADIUS * np.cos(u)) - np.maximum(
        s - STRAIGHT - RADIUS * math.pi / 2, 0
    )
    y = np.where(s < STRAIGHT, s, STRAIGHT + RADIUS * np.sin(u))
    return np.stack([x, y], -1)


def track_reference(stop: bool = False) -> dict:
    """Drive the reference for `DURATION` s with the default vehicle and controller -> {"cross_track":
    max distance to the reference's path, "position": max distance to where the reference is at that
    time, "final_position": that distance at the end, "final_speed"} (m, m/s)."""
    model, control = BicycleModel(), TrajectoryController()
    state = model.state_at_origin(0.0, 0.0, math.pi / 2, V0)
    path = reference(np.arange(0.0, DURATION + 5.0, 0.01), stop)
    cross, error = [], []
    for i in range(int(round(DURATION / 0.1))):
        t, pose = i * 0.1, model.origin_pose(state)
        if i % 5 == 0:  # a new plan at 2 Hz, made where the car is now
            plan, origin, t_plan = reference(t + 0.5 * np.arange(1, 7), stop), np.array(pose[:2]), t
        command = control.step(to_frame(plan, pose), state.speed, 0.1, t - t_plan, to_frame(origin, pose))
        state = model.step(state, command, 0.1)
        position = np.array(model.origin_pose(state)[:2])
        cross.append(np.linalg.norm(path - position, axis=1).min())
        error.append(np.linalg.norm(position - reference(t + 0.1, stop)))
    return {
        "cross_track": float(max(cross)),
        "position": float(max(error)),
        "final_position": float(error[-1]),
        "final_speed": float(state.speed),
    }
