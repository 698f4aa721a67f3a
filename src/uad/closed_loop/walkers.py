"""Pedestrians that wait for the ego before they step onto the road.

The town's walkers (`uad.data.synthetic.pedestrians`) are closed-form functions of time, because in
the open-loop data the expert yields to them. In closed loop the ego may not be the expert, so each
walker runs on its own clock: the clock advances with simulated time, except that a walker about to
start its crossing holds at the kerb while a moving ego would reach its crossing in under
`yield_time` seconds, or while the ego's body stands on it. Once on the road a walker keeps going
(it cannot undo a step), so a walker that stepped out while the ego was further away is what the ego
has to see and brake for.

Route crossers (`mark_route_crossers`: the walkers the town places to cross the ego's route, timed
for the expert's nominal arrival 3.5-7.5 s later) are timed for the actual ego instead: one that
reaches the kerb while the ego is still more than `CROSS_LEAD` seconds away waits there until it is
that close, then steps out. So every agent meets them, however fast it drives; an agent faster than
the expert still meets them by the clock, as in the data. `react=False` turns both rules off: with
every clock equal to the scene time the positions are exactly those of `walker_tracks`, which is
what the open-loop scenes use.
"""

from __future__ import annotations

import numpy as np

from uad.data.synthetic.pedestrians import WALK_OFFSET, Walker, walker_tracks
from uad.data.synthetic.polyline import pad_paths
from uad.data.synthetic.roads import JUNCTION, ROAD_HALF

EGO_BACK, EGO_FRONT = 1.55, 2.55  # m behind / ahead of the LiDAR origin the ego body reaches
CROSS_LEAD = 5.0  # s: a route crosser steps out when the ego is this far away (the data: 3.5-7.5 s)


class ReactiveWalkers:
    def __init__(self, walkers: list[Walker], start_time: float, yield_time: float = 2.0, react: bool = True):
        self.walkers = walkers
        self.clock = np.full(len(walkers), float(start_time))
        self.waiting = np.zeros(len(walkers), dtype=bool)
        self.t_cross = np.array([w.t_cross for w in walkers], dtype=np.float64)
        self.yield_time, self.react = float(yield_time), bool(react)
        self.cross_s = np.full(len(walkers), np.nan)  # route arc length of each route crosser's crossing
        self._constants()

    def _constants(self) -> None:
        """Per-walker arrays of `walker_tracks`' closed form, base paths padded to one array."""
        ws = self.walkers
        self.n = len(ws)
        if not ws:
            return
        self._points, self._heading, _ = pad_paths([w.base for w in ws])  # (P, S, 2), (P, S)
        self._size = np.array([len(w.base.points) for w in ws])
        self._step = np.array([w.base.step for w in ws])
        self._lo = np.full(self.n, JUNCTION - 1.0)
        self._span = np.array([w.base.length - JUNCTION + 1.0 for w in ws]) - self._lo
        for name in ("side", "s0", "direction", "speed", "cross_speed"):
            setattr(self, "_" + name, np.array([getattr(w, name) for w in ws], dtype=np.float64))
        self._duration = 2.0 * WALK_OFFSET / self._cross_speed

    def copy(self) -> ReactiveWalkers:
        out = object.__new__(ReactiveWalkers)
        out.__dict__.update(self.__dict__)
        out.clock, out.waiting = self.clock.copy(), self.waiting.copy()
        return out

    def state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions [P, 2], yaw [P] and speed [P] at each walker's clock (waiting walkers stand)."""
        if not self.n:
            return np.zeros((0, 2)), np.zeros(0), np.zeros(0)
        xy, yaw, speed = self.tracks(self.clock)
        return xy, yaw, np.where(self.waiting, 0.0, speed)

    def crossing(self) -> np.ndarray:
        """bool [P]: the walker is on the road now (between the start and the end of its crossing)."""
        into = self.clock - self.t_cross
        return (into > 0) & (into < self._duration)

    def tracks(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """`walker_tracks` with one time per walker, vectorised over walkers (same formulas)."""
        crossing = np.clip(t - self.t_cross, 0.0, self._duration)
        walked = self._s0 + self._direction * self._speed * (t - crossing) - self._lo
        phase = np.mod(walked, 2.0 * self._span)
        s = self._lo + self._span - np.abs(phase - self._span)
        forward = np.where(phase < self._span, 1.0, -1.0) * np.sign(self._direction)
        lateral = self._side * WALK_OFFSET * (1.0 - 2.0 * crossing / self._duration)
        u = np.clip(s / self._step, 0.0, self._size - 1.0)  # Path.at, per walker
        i = np.minimum(np.floor(u).astype(int), self._size - 2)
        f, rows = u - i, np.arange(self.n)
        centre = self._points[rows, i] * (1 - f)[:, None] + self._points[rows, i + 1] * f[:, None]
        heading = self._heading[rows, i] * (1 - f) + self._heading[rows, i + 1] * f
        right = np.stack([np.sin(heading), -np.cos(heading)], axis=-1)
        xy = centre + lateral[:, None] * right
        is_crossing = (crossing > 0) & (crossing < self._duration)
        walk_yaw = heading + np.where(forward > 0, 0.0, np.pi)
        yaw = np.where(is_crossing, heading + self._side * np.pi / 2, walk_yaw)
        return xy, yaw, np.where(is_crossing, self._cross_speed, self._speed)

    def crossing_points(self, rows: np.ndarray) -> np.ndarray:
        """[R, 2]: the road centre where walkers `rows` cross (their kerb position projected)."""
        out = np.zeros((len(rows), 2))
        for n, p in enumerate(rows):
            w = self.walkers[p]
            xy, _, _ = walker_tracks([w], self.t_cross[p : p + 1])
            out[n] = w.base.points[np.argmin(((w.base.points - xy[0, 0]) ** 2).sum(1))]
        return out

    def mark_route_crossers(self, path, max_offset: float = 8.0) -> None:
        """Find the walkers whose crossing is on the route (a sidewalk beside it, parallel to it)."""
        for p in np.flatnonzero(np.isfinite(self.t_cross)):
            kerb = self.tracks(np.where(np.arange(self.n) == p, self.t_cross, 0.0))[0][p]
            d = ((path.points - kerb) ** 2).sum(1)
            i = int(np.argmin(d))
            w = self.walkers[p]
            _, heading = w.base.at(float(np.argmin(((w.base.points - kerb) ** 2).sum(1))) * w.base.step)
            if d[i] < max_offset**2 and abs(np.cos(heading - path.heading[i])) > 0.9:
                self.cross_s[p] = i * path.step

    def advance(self, dt: float, ego_pose: tuple, ego_speed: float, ego_s: float = 0.0) -> None:
        """Advance every clock by dt, holding walkers at the kerb for an approaching ego (and route
        crossers for an ego still more than CROSS_LEAD away; ego_s = its route arc length)."""
        starting = (self.clock <= self.t_cross) & (self.t_cross < self.clock + dt + 1e-9)
        hold = np.zeros(len(self.walkers), dtype=bool)
        if self.react and starting.any():
            rows = np.flatnonzero(starting)
            hold[rows] = self._ego_near(self.crossing_points(rows), ego_pose, ego_speed)
            gap = self.cross_s[rows] - ego_s - EGO_FRONT  # NaN for walkers off the route
            hold[rows] |= (gap > 0) & (gap > CROSS_LEAD * max(ego_speed, 1.0))
        self.waiting = hold
        self.clock = np.where(hold, self.t_cross, self.clock + dt)

    def _ego_near(self, points: np.ndarray, pose: tuple, speed: float) -> np.ndarray:
        heading = np.array([np.cos(pose[2]), np.sin(pose[2])])
        rel = points - np.array(pose[:2])
        along = rel @ heading
        lateral = np.abs(rel[:, 0] * heading[1] - rel[:, 1] * heading[0])
        on_road = lateral < ROAD_HALF + 2.0
        on_crossing = on_road & (along > -EGO_BACK - 1.0) & (along < EGO_FRONT + 1.0)
        gap = np.maximum(along - EGO_FRONT, 0.0)
        approaching = (
            on_road & (along > -EGO_BACK) & (speed > 0.5) & (gap < self.yield_time * max(speed, 0.5))
        )
        return on_crossing | approaching
