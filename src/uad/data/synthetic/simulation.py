"""One town scene: road network, map, actors and a 10 Hz simulation, 20 s long with 2 Hz keyframes.

`simulate_scene(seed, index)` is a pure function of its arguments (one `numpy.random.default_rng([seed,
index])` stream, no global RNG), so every worker can rebuild any scene and get the same bits. The
simulation starts `WARMUP` seconds before the first keyframe so that traffic has settled.
`crossers` > 0 adds that many pedestrians crossing the ego's route, from a stream of their own, so the
rest of the scene is bit-identical to the one without them (the train option `data.dataset.crossers`).
Actor states are kept at keyframes (what samples need); the ego is kept at 10 Hz for its kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uad.classes import CLASS_TO_GROUP
from uad.data.synthetic.actors import ActorTable
from uad.data.synthetic.buildings import generate_buildings
from uad.data.synthetic.expert import (
    EGO_CENTER_AHEAD,
    EGO_LENGTH,
    EGO_WIDTH,
    braking_for_obstacle,
    ego_kinematics,
    plan_ego,
)
from uad.data.synthetic.map import MapRaster, map_raster, road_polygons
from uad.data.synthetic.pedestrians import walker_tracks
from uad.data.synthetic.polyline import pad_paths
from uad.data.synthetic.roads import RoadNetwork, Route, generate_network
from uad.data.synthetic.spawn import crossers_rng, spawn
from uad.data.synthetic.traffic import REASONS, Movers, Objects, step_movers

DT, KEYFRAME_EVERY, KEYFRAMES, WARMUP = 0.1, 5, 40, 3.0
GROUP_REASON = {"vehicle": 1, "pedestrian": 2, "barrier": 3}


@dataclass
class Scene:
    name: str
    network: RoadNetwork
    raster: MapRaster
    road_polygons: list  # world frame, [P, 2] each
    buildings: np.ndarray  # [B, 7] world boxes (x, y, z above ground, l, w, h, yaw)
    building_colours: np.ndarray  # [B, 3]
    route: Route
    labels: np.ndarray  # [A] fine class index
    sizes: np.ndarray  # [A, 3] l, w, h
    colours: np.ndarray  # [A, 3]
    actor_xy: np.ndarray  # [K, A, 2] world, at keyframes
    actor_yaw: np.ndarray  # [K, A]
    ego_xy: np.ndarray  # [T, 2] LiDAR origin, 10 Hz (T = all steps incl. warm-up)
    ego_yaw: np.ndarray  # [T]
    ego_status: dict  # field -> [T]
    ego_reason: np.ndarray  # [T] index into traffic.REASONS
    ego_braking: np.ndarray  # [T] bool
    keyframe_steps: np.ndarray  # [K] step index of each keyframe
    # [steps] the ego's route arc length at every step of ego_xy (m): a drive's tracker writes it, a clean
    # scene's is found once on first use (`uad.data.synthetic.target_point.scene_target`)
    route_s: np.ndarray | None = None

    @property
    def num_keyframes(self) -> int:
        return len(self.keyframe_steps)


def simulate_scene(
    seed: int, index: int, name: str | None = None, keyframes: int = KEYFRAMES, crossers: int = 0
) -> Scene:
    rng = np.random.default_rng([int(seed), int(index)])
    net = generate_network(rng)
    ego = plan_ego(net, rng)
    spawned = spawn(net, rng, ego.route, ego.v_init, ego.v0, crossers, crossers_rng(seed, index))
    buildings, building_colours = generate_buildings(net, rng)
    warm = int(round(WARMUP / DT))
    steps = warm + (keyframes - 1) * KEYFRAME_EVERY + 1
    times = (np.arange(steps) - warm) * DT

    table: ActorTable = spawned.actors
    labels, sizes, colours = table.arrays()
    groups = np.array([GROUP_REASON[CLASS_TO_GROUP[n]] for n in table.names], dtype=np.int64)
    vehicles = spawned.vehicles
    paths = [v[1] for v in vehicles] + [ego.route.path]
    points, heading, curvature = pad_paths(paths)
    v_ids = np.array([v[0] for v in vehicles], dtype=np.int64)
    movers = Movers(
        points,
        heading,
        curvature,
        ego.route.path.step,
        front=np.append(sizes[v_ids, 0] / 2, EGO_CENTER_AHEAD + EGO_LENGTH / 2),
        width=np.append(sizes[v_ids, 1], EGO_WIDTH),
        v0=np.array([v[4] for v in vehicles] + [ego.v0]),
        s=np.array([v[2] for v in vehicles] + [0.0]),
        v=np.array([v[3] for v in vehicles] + [ego.v_init]),
        stop_s=np.array([v[5] for v in vehicles] + [np.inf]),
        stop_time=np.array([v[6] for v in vehicles] + [0.0]),
    )
    ahead = np.append(np.zeros(len(vehicles)), EGO_CENTER_AHEAD)
    w_ids = np.array([w[0] for w in spawned.walkers], dtype=np.int64)
    walk_xy, walk_yaw, walk_speed = walker_tracks([w[1] for w in spawned.walkers], times)
    s_ids = np.array([s[0] for s in spawned.statics], dtype=np.int64)
    static_xy = np.array([s[1:3] for s in spawned.statics]).reshape(-1, 2)
    static_yaw = np.array([s[3] for s in spawned.statics])
    n_obj = len(vehicles) + 1 + len(w_ids) + len(s_ids)
    obj_length = np.concatenate([sizes[v_ids, 0], [EGO_LENGTH], sizes[w_ids, 0], sizes[s_ids, 0]])
    obj_width = np.concatenate([sizes[v_ids, 1], [EGO_WIDTH], sizes[w_ids, 1], sizes[s_ids, 1]])
    obj_group = np.concatenate([groups[v_ids], [1], groups[w_ids], groups[s_ids]])
    obj_mover = np.full(n_obj, -1)
    obj_mover[: len(vehicles) + 1] = np.arange(len(vehicles) + 1)
    obj_static = np.zeros(n_obj, dtype=bool)
    obj_static[len(vehicles) + 1 + len(w_ids) :] = True

    actor_xy = np.zeros((steps, len(labels), 2))
    actor_yaw = np.zeros((steps, len(labels)))
    actor_xy[:, s_ids], actor_yaw[:, s_ids] = static_xy, static_yaw
    actor_xy[:, w_ids], actor_yaw[:, w_ids] = walk_xy, walk_yaw
    ego_xy, ego_yaw, ego_speed = np.zeros((steps, 2)), np.zeros(steps), np.zeros(steps)
    ego_accel, ego_reason = np.zeros(steps), np.zeros(steps, dtype=np.int64)
    for i in range(steps):
        xy, yaw = movers.pose()
        centre = xy + ahead[:, None] * np.stack([np.cos(yaw), np.sin(yaw)], 1)
        actor_xy[i, v_ids], actor_yaw[i, v_ids] = centre[:-1], yaw[:-1]
        ego_xy[i], ego_yaw[i], ego_speed[i] = xy[-1], yaw[-1], movers.v[-1]
        objects = Objects(
            xy=np.concatenate([centre, walk_xy[i], static_xy]),
            yaw=np.concatenate([yaw, walk_yaw[i], static_yaw]),
            length=obj_length,
            width=obj_width,
            speed=np.concatenate([movers.v, walk_speed[i], np.zeros(len(s_ids))]),
            group=obj_group,
            mover=obj_mover,
            static=obj_static,
        )
        accel, reason = step_movers(movers, objects, DT)
        ego_accel[i], ego_reason[i] = accel[-1], reason[-1]

    keyframe_steps = warm + np.arange(keyframes) * KEYFRAME_EVERY
    status = ego_kinematics(ego_xy, ego_yaw, ego_speed, DT)
    return Scene(
        name=name or f"town-{seed}-{index:04d}",
        network=net,
        raster=map_raster(net),
        road_polygons=road_polygons(net),
        buildings=buildings,
        building_colours=building_colours,
        route=ego.route,
        labels=labels,
        sizes=sizes,
        colours=colours,
        actor_xy=actor_xy[keyframe_steps],
        actor_yaw=actor_yaw[keyframe_steps],
        ego_xy=ego_xy,
        ego_yaw=ego_yaw,
        ego_status=status,
        ego_reason=ego_reason,
        ego_braking=braking_for_obstacle(ego_reason, ego_accel, ego_speed),
        keyframe_steps=keyframe_steps,
    )


__all__ = ["REASONS", "Scene", "simulate_scene"]
