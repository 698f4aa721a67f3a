"""Where the actors of a scene start: background traffic near the ego's route, plus the situations the
expert has to react to (slower leaders that stop, pedestrians crossing ahead, parked cars and road
works narrowing its lane), placed along the ego route so that most scenes hold some of them.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from uad.data.synthetic.actors import MOVING_VEHICLES, PARKED_VEHICLES, ActorTable, desired_speed, pick_class
from uad.data.synthetic.pedestrians import Walker
from uad.data.synthetic.polyline import Path
from uad.data.synthetic.roads import JUNCTION, LANE_WIDTH, ROAD_HALF, RoadNetwork, Route, random_route

LEADERS = (("car", 0.8), ("motorcycle", 0.1), ("bicycle", 0.1))
CROSSERS_STREAM = 7919  # the extra route crossers' stream: [seed, index, variation, CROSSERS_STREAM]
PARK_OFFSET = (
    ROAD_HALF + 0.6 - LANE_WIDTH / 2
)  # parked-car centre, right of the lane centre (half on the kerb)


@dataclass
class Spawned:
    actors: ActorTable = field(default_factory=ActorTable)
    vehicles: list = field(default_factory=list)  # (actor, path, s0, v_init, v0, stop_s, stop_time)
    statics: list = field(default_factory=list)  # (actor, x, y, yaw)
    walkers: list = field(default_factory=list)  # (actor, Walker)


def crossers_rng(seed: int, index: int, variation: int = 0) -> np.random.Generator:
    """The stream of scene (seed, index, variation)'s extra route crossers (`spawn(crossers=...)`)."""
    return np.random.default_rng([int(seed), int(index), int(variation), CROSSERS_STREAM])


def lane_pose(net: RoadNetwork, lane: tuple, p: float, right: float = 0.0):
    """World position and heading at arc length p of a lane, shifted `right` metres to its right."""
    xy, heading = Path.from_points(net.lane(*lane), 0.5).at(p)
    return xy + right * np.array([np.sin(heading), -np.cos(heading)]), float(heading)


def _on_route_lane(route: Route, rng: np.random.Generator, lo: float, hi: float, margin: float = 8.0):
    """A route arc length in [lo, hi] that lies on a lane (not a junction), with its lane and lane arc."""
    for _ in range(20):
        s = rng.uniform(lo, hi)
        for a, b, lane in route.lanes:
            if a + margin < s < b - margin and s - a > margin:
                return s, lane, s - a
    return None


def spawn(
    net: RoadNetwork,
    rng: np.random.Generator,
    ego: Route,
    ego_v: float,
    ego_v0: float,
    crossers: int = 0,
    crossers_rng: np.random.Generator | None = None,
) -> Spawned:
    """The scene's actors from `rng`; `crossers` > 0 adds that many walkers crossing the ego's route,
    drawn from `crossers_rng` after everything else, so the rest of the scene is as without them."""
    if crossers < 0:
        raise ValueError(f"spawn: crossers must be >= 0, got {crossers}")
    if crossers and crossers_rng is None:
        raise ValueError("spawn: crossers > 0 needs crossers_rng (a stream of their own)")
    out = Spawned()
    taken = [ego.path.points[0]]

    def free(xy, radius=11.0):
        return all(np.linalg.norm(xy - t) > radius for t in taken)

    # leaders share the ego's path: they slow it down, and some stop for a while (drop-offs, parking)
    for _ in range(int(rng.choice(3, p=[0.35, 0.45, 0.2]))):
        s0 = rng.uniform(14.0, 70.0)
        xy, _ = ego.path.at(s0)
        if not free(xy, 12.0):
            continue
        taken.append(xy)
        name = pick_class(rng, LEADERS)
        v0 = desired_speed(rng, name) * rng.uniform(0.5, 0.9)
        stop = s0 + rng.uniform(15.0, 150.0) if rng.random() < 0.6 else np.inf
        out.vehicles.append(
            (out.actors.add(rng, name), ego.path, s0, min(v0, ego_v), v0, stop, rng.uniform(2, 7))
        )
    # background traffic on the lanes around the first part of the route, both directions
    nodes = {lane[0] for _, _, lane in ego.lanes[:6]} | {lane[1] for _, _, lane in ego.lanes[:6]}
    near = [d for d in net.directed_edges() if d[0] in nodes or d[1] in nodes]
    for _ in range(int(rng.integers(8, 17))):
        lane = near[int(rng.integers(len(near)))]
        length = Path.from_points(net.lane(*lane)).length
        p = rng.uniform(0.0, max(length - 2.0, 1.0))
        xy, _ = lane_pose(net, lane, p)
        if not free(xy):
            continue
        taken.append(xy)
        name = pick_class(rng, MOVING_VEHICLES)
        route = random_route(net, rng, lane, p, 320.0)
        v0 = desired_speed(rng, name)
        stop = rng.uniform(20.0, 200.0) if rng.random() < 0.15 else np.inf
        out.vehicles.append(
            (
                out.actors.add(rng, name),
                route.path,
                0.0,
                rng.uniform(0.3, 1.0) * v0,
                v0,
                stop,
                rng.uniform(2, 6),
            )
        )
    # parked vehicles along the ego's kerb (the expert passes them with caution) and around
    for k in range(int(rng.integers(0, 5)) + int(rng.integers(0, 4))):
        on_route = k < 3
        pick = _on_route_lane(ego, rng, 15.0, 260.0) if on_route else None
        lane = pick[1] if pick else near[int(rng.integers(len(near)))]
        p = pick[2] if pick else rng.uniform(5.0, Path.from_points(net.lane(*lane)).length - 5.0)
        xy, yaw = lane_pose(net, lane, p, PARK_OFFSET)
        if free(xy, 7.0):
            taken.append(xy)
            out.statics.append((out.actors.add(rng, pick_class(rng, PARKED_VEHICLES)), *xy, yaw))
    _road_works(net, rng, ego, out, near, taken)
    _pedestrians(net, rng, ego, out, near, ego_v, ego_v0)
    if crossers:
        _route_crossers(net, crossers_rng, ego, out, ego_v, ego_v0, crossers)
    return out


def _road_works(net, rng, ego, out, near, taken):
    """Rows of cones or barriers along the kerb; on the ego route they narrow its lane by 0.15-0.45 m."""
    for k in range(int(rng.choice(3, p=[0.45, 0.4, 0.15])) + int(rng.integers(0, 3))):
        pick = _on_route_lane(ego, rng, 25.0, 230.0, 12.0) if k == 0 else None
        lane = pick[1] if pick else near[int(rng.integers(len(near)))]
        p = pick[2] if pick else rng.uniform(8.0, Path.from_points(net.lane(*lane)).length - 12.0)
        name = "traffic_cone" if rng.random() < 0.55 else "barrier"
        intrusion = rng.uniform(0.15, 0.45) if pick else rng.uniform(-1.5, -0.3)  # elsewhere: on the kerb
        count, spacing = (
            (int(rng.integers(4, 8)), 2.5) if name == "traffic_cone" else (int(rng.integers(2, 5)), 2.3)
        )
        for i in range(count):
            a = out.actors.add(rng, name)
            width = out.actors.sizes[a][1]
            xy, yaw = lane_pose(net, lane, p + i * spacing, LANE_WIDTH / 2 - intrusion + width / 2)
            out.statics.append((a, *xy, yaw))
        if rng.random() < 0.4:
            xy, yaw = lane_pose(net, lane, p + count * spacing / 2, LANE_WIDTH / 2 + 2.0)
            if all(np.linalg.norm(xy - t) > 6.0 for t in taken):
                out.statics.append((out.actors.add(rng, "construction_vehicle"), *xy, yaw))


def _pedestrians(net, rng, ego, out, near, ego_v, ego_v0):
    """Walkers on the sidewalks; some cross ahead of the ego roughly when it gets there."""
    _route_crossers(net, rng, ego, out, ego_v, ego_v0, int(rng.choice(4, p=[0.2, 0.35, 0.3, 0.15])))
    for _ in range(int(rng.integers(8, 19))):
        u, v, e = near[int(rng.integers(len(near)))]
        base = Path.from_points(net.centerline(u, v, e))
        speed = rng.uniform(0.8, 1.6) if rng.random() < 0.8 else 0.0
        t_cross = rng.uniform(-3.0, 18.0) if rng.random() < 0.2 else np.inf
        walker = Walker(
            base,
            float(rng.choice([-1.0, 1.0])),
            rng.uniform(JUNCTION, base.length - JUNCTION),
            float(rng.choice([-1.0, 1.0])),
            speed,
            t_cross,
            rng.uniform(1.1, 1.6),
        )
        out.walkers.append((out.actors.add(rng, "pedestrian"), walker))


def _route_crossers(net, rng, ego, out, ego_v, ego_v0, count: int):
    """`count` walkers on the ego route's sidewalks that cross ahead of it roughly when it gets there
    (3.5-7.5 s before the expert's nominal arrival); half walk the sidewalk before, half stand."""
    v_nominal = 0.5 * (ego_v + ego_v0) + 0.5
    for _ in range(count):
        pick = _on_route_lane(ego, rng, 20.0, 200.0, 10.0)
        if pick is None:
            continue
        s, (u, v, e), p = pick
        base = Path.from_points(net.centerline(u, v, e))
        speed = rng.uniform(0.8, 1.4) if rng.random() < 0.5 else 0.0
        t_cross = s / v_nominal - 3.0 - rng.uniform(0.5, 4.5)
        direction = float(rng.choice([-1.0, 1.0]))
        s0 = JUNCTION + p - direction * speed * t_cross
        walker = Walker(
            base, float(rng.choice([-1.0, 1.0])), s0, direction, speed, t_cross, rng.uniform(1.1, 1.6)
        )
        out.walkers.append((out.actors.add(rng, "pedestrian"), walker))
