"""Leaderboard-1.0 scoring of closed-loop routes: route completion, infraction penalty, driving score.

As CARLA's leaderboard 1.0 (`leaderboard/utils/statistics_manager.py`, `srunner` criteria):

- route completion RC in [0, 100]: the share of the route's length the agent progressed along it
  (100 when it reached the end);
- penalty: the product over infractions of 0.50 (collision with a pedestrian), 0.60 (a vehicle),
  0.65 (a static object: barriers, cones, buildings), 0.70 (red light), 0.80 (stop sign). The town
  has neither traffic lights nor stop signs, so the last two never occur; they stay in the table so
  that a town that gains them is scored as CARLA would;
- driving outside the route's lanes (off the road or in the opposite lane, `RouteMonitor`): the
  leaderboard's code multiplies the penalty by (1 - outside / driven), with `driven` the route
  distance completed so far. RC x (1 - outside / driven) = 100 (driven - outside) / length, so this
  is the same as its documentation's "that share of the route does not count towards RC"; we report
  both RC and that reduced value (`rc_in_lanes`);
- driving score DS = RC x penalty x (1 - outside / driven) per route; the run's DS is its mean.

Route ends (blocked, timeout, route deviation) carry no penalty: they only stop RC from growing.
Infractions per km divide counts by the kilometres driven along the routes.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from uad.closed_loop.junctions import turn_counts

PENALTIES = {
    "collision_pedestrian": 0.50,
    "collision_vehicle": 0.60,
    "collision_static": 0.65,
    "red_light": 0.70,
    "stop_sign": 0.80,
}
ENDS = ("completed", "blocked", "timeout", "route_deviation")
KINDS = (*PENALTIES, "outside_route_lanes", "blocked", "timeout", "route_deviation")


@dataclass
class Infraction:
    """One event: kind (see KINDS), simulated time (s since the agent took over), world position of
    the ego, the other actor (id and class, -1 / "" for none) and a free-text detail."""

    kind: str
    time: float
    x: float
    y: float
    actor: int = -1
    actor_class: str = ""
    detail: str = ""

    def to_dict(self) -> dict:
        return {k: (round(v, 3) if isinstance(v, float) else v) for k, v in asdict(self).items()}


@dataclass
class RouteResult:
    route: str
    agent: str
    length: float  # m of route to drive
    progress: float  # m driven along the route (<= length)
    outside: float  # m of that progress driven outside the route's lanes
    end: str  # one of ENDS
    duration: float  # simulated seconds
    infractions: list = field(default_factory=list)  # [Infraction]
    timing: dict = field(default_factory=dict)  # wall seconds: render, model, simulation, total; ticks
    # share of the planning ticks whose plan departs from the ego-state extrapolation (situations.py)
    departure_share: float = float("nan")
    situations: dict = field(default_factory=dict)  # what the route holds (situations.route_situations)
    # per planning tick: status seen, command, plan (runner.tick_record)
    ticks: list = field(default_factory=list)
    # every junction passage: command, span (m of progress) and outcome (junctions.py)
    junctions: list = field(default_factory=list)

    @property
    def score(self) -> dict:
        return route_score(
            self.length, self.progress, self.outside, self.infractions, self.end == "completed"
        )

    def to_dict(self) -> dict:
        return {
            "route": self.route,
            "agent": self.agent,
            **{k: round(v, 4) for k, v in self.score.items()},
            "length_m": round(self.length, 2),
            "progress_m": round(self.progress, 2),
            "outside_m": round(self.outside, 2),
            "end": self.end,
            "duration_s": round(self.duration, 2),
            "infractions": [i.to_dict() for i in self.infractions],
            "departure_share": round(self.departure_share, 4),
            "situations": self.situations,
            "junctions": self.junctions,
            "timing_s": {k: round(v, 3) for k, v in self.timing.items()},
            "ticks": self.ticks,
        }


def route_score(length: float, progress: float, outside: float, infractions: list, completed: bool) -> dict:
    """{rc, rc_in_lanes, penalty (collisions and lights only), outside_share, ds} of one route."""
    if length <= 0:
        raise ValueError(f"route score: route length must be > 0, got {length}")
    rc = 100.0 if completed else float(np.clip(100.0 * progress / length, 0.0, 100.0))
    share = float(np.clip(outside / progress, 0.0, 1.0)) if progress > 0 else 0.0
    penalty = float(np.prod([PENALTIES[i.kind] for i in infractions if i.kind in PENALTIES]))
    return {
        "rc": rc,
        "rc_in_lanes": rc * (1.0 - share),
        "penalty": penalty,
        "outside_share": share,
        "ds": rc * penalty * (1.0 - share),
    }


def summarize(results: list[RouteResult]) -> dict:
    """Mean DS / RC / penalty over routes, infractions per km by kind, route ends, km and time."""
    if not results:
        raise ValueError("summarize: no route results")
    scores = [r.score for r in results]
    km = sum(r.progress for r in results) / 1000.0
    counts = {k: sum(1 for r in results for i in r.infractions if i.kind == k) for k in PENALTIES}
    wall = sum(r.timing.get("total", 0.0) for r in results)
    sim = sum(r.duration for r in results)
    return {
        "routes": len(results),
        "ds": float(np.mean([s["ds"] for s in scores])),
        "rc": float(np.mean([s["rc"] for s in scores])),
        "rc_in_lanes": float(np.mean([s["rc_in_lanes"] for s in scores])),
        "penalty": float(np.mean([s["penalty"] for s in scores])),
        "outside_share": float(np.mean([s["outside_share"] for s in scores])),
        "km": km,
        "counts": counts,
        "per_km": {k: (v / km if km > 0 else float("nan")) for k, v in counts.items()},
        "ends": {e: sum(1 for r in results if r.end == e) for e in ENDS},
        "sim_s": sim,
        "wall_s": wall,
        "ticks": int(sum(r.timing.get("ticks", 0) for r in results)),
        "departure_share": _finite_mean([r.departure_share for r in results]),
        "turns": turn_counts([r.junctions for r in results]),  # junction passages per command
        # per route, what a paired comparison of two runs reads (closed_loop.compare), without the ticks
        "per_route": {
            r.route: {**{k: round(v, 4) for k, v in r.score.items()}, "end": r.end, "junctions": r.junctions}
            for r in results
        },
        "timing_s": {
            k: sum(r.timing.get(k, 0.0) for r in results)
            for k in ("render", "model", "simulation", "animation", "total")
        },
    }


def _finite_mean(values: list) -> float:
    finite = [v for v in values if np.isfinite(v)]
    return float(np.mean(finite)) if finite else float("nan")
