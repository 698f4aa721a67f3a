"""Longitudinal behaviour of every lane-following mover (background vehicles and the ego expert).

Each mover follows a fixed path; per 10 Hz step it looks 50 m ahead along that path, finds the
objects whose footprint reaches into its corridor, and drives with the Intelligent Driver Model
behind the nearest one. Crossing conflicts (two movers in each other's corridor) are resolved by a
fixed priority so that junctions never deadlock. Speed limits anticipate curvature (turns) and
static obstacles next to the corridor (narrowed lanes, parked cars) with a comfortable deceleration.
All of it is vectorised over movers x look-ahead points x objects.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

A_MAX, B_COMF, GAP_MIN, HEADWAY = 1.6, 2.0, 2.5, 1.3  # IDM parameters (m/s^2, m/s^2, m, s)
A_LAT = 2.2  # lateral acceleration allowed in turns (m/s^2)
CAUTION_SPEED = 3.5  # speed next to an obstacle that narrows the lane (m/s)
LOOK_STEP, LOOK_POINTS = 2.0, 26  # look-ahead sampling (m), number of points
BLOCK_MARGIN, CAUTION_MARGIN = 0.3, 1.1  # lateral clearance (m) that blocks / that calls for caution
REASONS = ("free", "vehicle", "pedestrian", "barrier", "stop", "curve", "caution")


@dataclass
class Objects:
    """Every footprint of one time step: centre [J, 2], yaw, length, width, speed, class group,
    the mover it belongs to (-1 for none) and whether it is static (parked, barrier); `seen_by`, when
    given, the one mover that sees each footprint (-1: every mover)."""

    xy: np.ndarray
    yaw: np.ndarray
    length: np.ndarray
    width: np.ndarray
    speed: np.ndarray
    group: np.ndarray  # 1 vehicle, 2 pedestrian, 3 barrier (REASONS indices)
    mover: np.ndarray
    static: np.ndarray
    seen_by: np.ndarray | None = None


@dataclass
class Movers:
    """Path-following agents: padded paths [V, S, 2] at `step`, state s (arc length), v (speed)."""

    points: np.ndarray
    heading: np.ndarray
    curvature: np.ndarray
    step: float
    front: np.ndarray  # path point -> front bumper (m)
    width: np.ndarray
    v0: np.ndarray  # desired speed
    s: np.ndarray
    v: np.ndarray
    stop_s: np.ndarray  # scheduled stop position on the path (inf = none)
    stop_time: np.ndarray  # how long the stop lasts (s)

    def pose(self, s=None):
        """Path point [V, 2] and heading [V] at arc length s (default: the current state)."""
        s = self.s if s is None else s
        u = np.clip(s / self.step, 0.0, self.points.shape[1] - 1.001)
        i = np.floor(u).astype(int)
        f = u - i
        rows = np.arange(len(u))
        xy = self.points[rows, i] * (1 - f)[:, None] + self.points[rows, i + 1] * f[:, None]
        return xy, self.heading[rows, i] * (1 - f) + self.heading[rows, i + 1] * f


def _idm_term(v, dv, gap):
    """IDM interaction deceleration (>= 0) for speed v, approach rate dv and gap."""
    desired = GAP_MIN + np.maximum(0.0, v * HEADWAY + v * dv / (2.0 * np.sqrt(A_MAX * B_COMF)))
    return A_MAX * (desired / np.maximum(gap, 0.1)) ** 2


def step_movers(movers: Movers, objects: Objects, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Advance all movers by dt; returns (acceleration [V], reason index [V] into REASONS)."""
    n, size = len(movers.s), movers.points.shape[1]
    ahead = np.arange(LOOK_POINTS) * LOOK_STEP  # (K,)
    idx = np.clip(np.round((movers.s[:, None] + ahead) / movers.step).astype(int), 0, size - 1)  # (V, K)
    rows = np.arange(n)[:, None]
    pts, hd, kappa = movers.points[rows, idx], movers.heading[rows, idx], movers.curvature[rows, idx]
    rel = objects.xy[None, None] - pts[:, :, None]  # (V, K, J, 2)
    k = np.argmin((rel**2).sum(-1), axis=1)  # (V, J) nearest look-ahead point per object
    rel_k = np.take_along_axis(rel, k[:, None, :, None], axis=1)[:, 0]  # (V, J, 2)
    hd_k = np.take_along_axis(hd, k, axis=1)  # (V, J)
    tx, ty = np.cos(hd_k), np.sin(hd_k)
    along = ahead[k] + rel_k[..., 0] * tx + rel_k[..., 1] * ty
    lateral = np.abs(-rel_k[..., 0] * ty + rel_k[..., 1] * tx)
    rel_yaw = objects.yaw[None] - hd_k
    half_lat = np.abs(0.5 * objects.length * np.sin(rel_yaw)) + np.abs(0.5 * objects.width * np.cos(rel_yaw))
    half_lon = np.abs(0.5 * objects.length * np.cos(rel_yaw)) + np.abs(0.5 * objects.width * np.sin(rel_yaw))
    clearance = lateral - half_lat - 0.5 * movers.width[:, None]
    gap = along - half_lon - movers.front[:, None]
    own = objects.mover[None] == np.arange(n)[:, None]
    in_range = (along > 0) & (gap > -1.5) & (gap < LOOK_STEP * (LOOK_POINTS - 1)) & ~own
    if objects.seen_by is not None:
        in_range &= (objects.seen_by[None] < 0) | (objects.seen_by[None] == np.arange(n)[:, None])
    blocking = in_range & (clearance < BLOCK_MARGIN)
    # crossing conflicts: when two movers block each other, the lower index goes first
    mutual = np.zeros_like(blocking)
    cols = np.flatnonzero(objects.mover >= 0)
    if len(cols):
        owner = objects.mover[cols]  # mover index of each mover object
        blocked_by = np.zeros((n, n), dtype=bool)  # (V, V): v is blocked by mover w
        np.logical_or.at(blocked_by, (slice(None), owner), blocking[:, cols])  # a mover may have several rows
        goes_first = blocked_by & blocked_by.T & (np.arange(n)[:, None] < np.arange(n)[None])
        mutual[:, cols] = goes_first[:, owner]
    blocking &= ~mutual
    caution = in_range & objects.static[None] & (clearance < CAUTION_MARGIN) & ~blocking
    # interaction: the most constraining blocking object (moving objects counted at their speed along the path)
    v = movers.v[:, None]
    lead_speed = np.maximum(objects.speed[None] * np.cos(rel_yaw), 0.0)
    term = np.where(blocking, _idm_term(v, v - lead_speed, gap), 0.0)  # (V, J)
    j = term.argmax(1)
    interaction = term[np.arange(n), j]
    reason = np.where(interaction > 0, objects.group[j], 0)
    stop_gap = movers.stop_s - movers.s - movers.front
    stop_term = np.where(stop_gap > -1.0, _idm_term(movers.v, movers.v, stop_gap), 0.0)
    reason = np.where(stop_term > interaction, 4, reason)
    interaction = np.maximum(interaction, stop_term)
    # speed limits anticipated with a comfortable deceleration: curvature ahead, lane narrowed ahead
    brake_dist = np.maximum(ahead[None] - movers.front[:, None], 0.0)
    curve_limit = np.sqrt(A_LAT / np.maximum(np.abs(kappa), 1e-4) + 2 * B_COMF * brake_dist).min(1)
    caution_gap = np.where(caution, np.maximum(gap, 0.0), np.inf).min(1)
    caution_limit = np.sqrt(CAUTION_SPEED**2 + 2 * B_COMF * caution_gap)
    target = np.minimum(movers.v0, np.minimum(curve_limit, caution_limit))
    free = np.maximum(A_MAX * (1.0 - (movers.v / np.maximum(target, 0.1)) ** 4), -2.0 * B_COMF)
    accel = np.clip(free - interaction, -8.0, A_MAX)
    limited = np.where(caution_limit < curve_limit, 6, 5)
    reason = np.where((reason == 0) & (target < movers.v0 - 0.5), limited, reason)
    # scheduled stops: count down while standing at the stop, then clear it
    at_stop = (stop_gap < GAP_MIN + 1.0) & (movers.v < 0.3)
    movers.stop_time = np.where(at_stop, movers.stop_time - dt, movers.stop_time)
    movers.stop_s = np.where(movers.stop_time <= 0, np.inf, movers.stop_s)
    movers.v = np.maximum(movers.v + accel * dt, 0.0)
    movers.s = movers.s + movers.v * dt
    return accel, reason
