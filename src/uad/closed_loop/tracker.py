"""Where the ego is on its route: arc length, lateral offset, distance to the route.

A windowed nearest-point search on the route's 0.5 m path, started from the last match, so that a
route passing near itself (or a junction's other arm) cannot make the progress jump. The route is
the path of the planning-frame origin (LiDAR), as in the town.
"""

from __future__ import annotations

import numpy as np

from uad.data.synthetic.roads import Route


class RouteTracker:
    BACK, AHEAD = 2.0, 3.0  # search window behind / ahead of the last match (m); ahead: 30 m/s at 10 Hz

    def __init__(self, route: Route):
        self.route = route
        self.points, self.step = route.path.points, route.path.step
        self.heading = route.path.heading
        self.index = 0
        self.s, self.lateral, self.distance = 0.0, 0.0, 0.0

    def update(self, xy) -> float:
        """Match a world point (the LiDAR origin); returns the arc length s."""
        p = np.asarray(xy, dtype=np.float64)
        lo = max(self.index - int(self.BACK / self.step), 0)
        hi = min(self.index + int(self.AHEAD / self.step) + 1, len(self.points))
        d = ((self.points[lo:hi] - p) ** 2).sum(1)
        self.index = lo + int(np.argmin(d))
        self.s = self.index * self.step
        rel = p - self.points[self.index]
        h = self.heading[self.index]
        self.lateral = float(-rel[0] * np.sin(h) + rel[1] * np.cos(h))  # > 0: left of the route
        self.distance = float(np.sqrt(d.min()))
        return self.s

    def in_junction(self, s: float | None = None) -> bool:
        """Whether arc length s (default: the current one) lies on a junction connector."""
        s = self.s if s is None else s
        return any(a <= s <= b for a, b, _ in self.route.turns)
