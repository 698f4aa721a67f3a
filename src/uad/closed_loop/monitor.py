"""Per-step criteria of one route (CARLA leaderboard 1.0): progress, collisions, lanes and route ends.

Called after every 10 Hz step with the world in its new state, so an infraction is recorded at the
step it happens:

- progress: the ego's arc length on the route (`RouteTracker`), counted once (its maximum), from the
  point where the agent took over; the route is completed within 1 m of its end;
- collisions: a contact with an actor counts when it begins and the same actor was not touched in the
  last `collision_memory` seconds (CARLA's CollisionTest registers an actor for 5 s); the ego drives
  on through what it hit (the town has no contact physics);
- outside the route's lanes (OutsideRouteLanesTest): the body centre has no road within
  `lane_tolerance` (off-road: sidewalk, kerb, grass) or, outside junctions, lies left of the road's
  centre line (the opposite lane). The route progress made meanwhile is the `outside` distance; each
  episode is also recorded as an event at its start;
- junction passages: each scored on its own (`junctions.py`);
- ends: no progress of `progress_step` for `blocked_time` (AgentBlockedTest); route deviation
  (InRouteTest): more than `max_deviation` from the route, or more than `far_share` of the route's
  length progressed while more than half of it away (the town has no walls: without this an agent
  could cut across a block's grass and still complete a looping route); the route timeout
  `timeout_per_metre` x length + `timeout_base`. The route is completed within 1 m of its end, with
  the ego within 10 m of the route (RouteCompletionTest).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uad.closed_loop.collision import contacts
from uad.closed_loop.junctions import JunctionMonitor
from uad.closed_loop.score import Infraction, RouteResult
from uad.data.synthetic.map import CENTER_LINE, MARKING, ROAD
from uad.data.synthetic.roads import LANE_WIDTH

DRIVABLE = (ROAD, MARKING, CENTER_LINE)


@dataclass
class ScoreConfig:
    blocked_time: float = 30.0  # s without progress that end a route (leaderboard: 180 s on 1-2 km routes)
    progress_step: float = 0.5  # m of route progress that count as progress
    timeout_per_metre: float = 0.4  # s per m of route (leaderboard 1.0 SECONDS_GIVEN_PER_METERS)
    timeout_base: float = 10.0  # s added to every route's timeout
    max_deviation: float = 30.0  # m from the route that end it (leaderboard InRouteTest)
    far_share: float = 0.3  # share of the route driven over max_deviation / 2 away that ends it (InRouteTest)
    lane_tolerance: float = 0.5  # m past the road edge still in lane (CARLA ALLOWED_OUT_DISTANCE)
    collision_memory: float = 5.0  # s before the same actor counts again (CARLA MAX_ID_TIME)

    def __post_init__(self):
        for name in ("blocked_time", "progress_step", "timeout_per_metre", "max_deviation"):
            if not getattr(self, name) > 0:
                raise ValueError(f"score: {name} must be > 0, got {getattr(self, name)}")


class RouteMonitor:
    def __init__(self, world, length: float, config: ScoreConfig | None = None):
        self.config = config or ScoreConfig()
        self.length, self.start = float(length), world.tracker.s
        self.timeout = self.config.timeout_per_metre * self.length + self.config.timeout_base
        self.progress = self.outside = self.far = 0.0
        self.infractions: list[Infraction] = []
        self.last_contact: dict[str, float] = {}
        self.mark, self.mark_time = 0.0, 0.0
        self.was_outside = False
        self.end: str | None = None
        self.time = 0.0
        self.junctions = JunctionMonitor(world.route.turns, self.start, self.length)

    def update(self, world, time: float) -> str | None:
        """Check the world after a step at `time` (s since take-over); returns the route end or None."""
        self.time = time
        cfg, (x, y, _) = self.config, world.ego_pose
        gain = max(min(world.tracker.s - self.start, self.length) - self.progress, 0.0)
        self.progress += gain
        if world.tracker.distance > 0.5 * cfg.max_deviation:
            self.far += gain
        reason = self._outside(world)
        if reason:
            self.outside += gain
            if not self.was_outside:
                self.infractions.append(Infraction("outside_route_lanes", time, x, y, detail=reason))
        self.was_outside = bool(reason)
        collision = False
        for key, actor, name, kind in contacts(world):
            last = self.last_contact.get(key, -math.inf)
            if time - last > cfg.collision_memory + 1e-6:
                collision = True
                self.infractions.append(
                    Infraction(kind, time, x, y, actor, name, f"ego speed {world.ego_speed:.2f} m/s")
                )
            self.last_contact[key] = time
        self.junctions.update(self.progress, bool(reason), collision)
        if self.progress >= self.mark + cfg.progress_step:
            self.mark, self.mark_time = self.progress, time
        if self.length - self.progress < 1.0 and world.tracker.distance < 10.0:
            self.end = "completed"
        elif world.tracker.distance > cfg.max_deviation or self.far > cfg.far_share * self.length:
            self.end = "route_deviation"
            self.infractions.append(
                Infraction(
                    "route_deviation",
                    time,
                    x,
                    y,
                    detail=f"{world.tracker.distance:.1f} m from the route, {self.far:.0f} m driven over "
                    f"{0.5 * cfg.max_deviation:g} m away",
                )
            )
        elif time - self.mark_time > cfg.blocked_time:
            self.end = "blocked"
            self.infractions.append(
                Infraction("blocked", time, x, y, detail=f"no progress for {cfg.blocked_time:g} s")
            )
        elif time >= self.timeout:
            self.end = "timeout"
            self.infractions.append(
                Infraction("timeout", time, x, y, detail=f"route timeout {self.timeout:.0f} s")
            )
        return self.end

    def _outside(self, world) -> str:
        """ "off road", "opposite lane" or "" for the ego's body centre now."""
        box = world.ego_box()
        r = world.raster
        angles = np.linspace(0.0, 2 * np.pi, 8, endpoint=False)
        pts = box[None, :2] + np.concatenate(
            [[[0.0, 0.0]], self.config.lane_tolerance * np.stack([np.cos(angles), np.sin(angles)], 1)]
        )
        col = np.floor((pts[:, 0] - r.origin[0]) / r.res).astype(int)
        row = np.floor((pts[:, 1] - r.origin[1]) / r.res).astype(int)
        inside = (row >= 0) & (row < r.classes.shape[0]) & (col >= 0) & (col < r.classes.shape[1])
        cls = np.where(
            inside, r.classes[row.clip(0, r.classes.shape[0] - 1), col.clip(0, r.classes.shape[1] - 1)], 0
        )
        if not np.isin(cls, DRIVABLE).any():
            return "off road"
        if not world.tracker.in_junction() and world.tracker.lateral > LANE_WIDTH / 2:
            return "opposite lane"
        return ""

    def result(self, route: str, agent: str, timing: dict | None = None) -> RouteResult:
        return RouteResult(
            route,
            agent,
            self.length,
            self.progress,
            self.outside,
            self.end or "timeout",
            self.time,
            list(self.infractions),
            dict(timing or {}),
            junctions=self.junctions.finish(self.end == "completed"),
        )
