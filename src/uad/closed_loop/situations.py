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
