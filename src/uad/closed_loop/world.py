"""The town as a stepping simulator whose ego is driven from outside (DESIGN.md §11).

`TownWorld(seed, index)` builds the world of open-loop scene (seed, index): the same random stream
draws the network, the expert's route, the actors and the buildings (`simulate_scene` is not
touched; its pieces are reused). It then steps at 10 Hz like `simulate_scene`, except that:

- the ego is not a mover following its route: its pose and speed come from outside (the bicycle
  model). It stays the last row of the IDM `Movers`, with the arc length of its actual position on
  the route and its actual speed, so background vehicles treat it as they treat the expert in the
  data: as a leader to follow and, in a crossing conflict, as the one that yields;
- pedestrians wait at the kerb for an approaching ego, and those whose crossing is on the route step
  out when the actual ego is 5 s away rather than when the expert would have been (`ReactiveWalkers`);
- nothing blocks a lane for good (`passable`): lane-blocking parked vehicles are left out (their
  rows keep NaN positions, so nothing draws or hits them) and background vehicles pass road works.

Before the agent takes over, `WARMUP` seconds run with the ego as the town's expert (its IDM mover on
the route), as in the data, so traffic has settled and the agent has real history frames.
`variation` > 0 redraws the actors (not the roads, route or buildings) from the stream
[seed, index, variation]: the same route with other traffic. `crossers` > 0 adds that many walkers
crossing the route, as `simulate_scene(crossers=...)` does (the recovery option of the same name).
`reactive=False` drops the last two differences: with the ego left to `step_as_expert` the world then
replays `simulate_scene` exactly (a test pins it), which is how the reuse of the town's pieces is checked.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from uad.classes import CLASS_TO_GROUP, CLASSES
from uad.closed_loop.passable import SQUEEZE_WIDTH, blocks_a_lane
from uad.closed_loop.tracker import RouteTracker
from uad.closed_loop.walkers import ReactiveWalkers
from uad.data.synthetic.buildings import generate_buildings
from uad.data.synthetic.expert import EGO_CENTER_AHEAD, EGO_LENGTH, EGO_WIDTH, plan_ego
from uad.data.synthetic.map import map_raster
from uad.data.synthetic.polyline import pad_paths
from uad.data.synthetic.roads import generate_network
from uad.data.synthetic.simulation import DT, GROUP_REASON, WARMUP
from uad.data.synthetic.spawn import crossers_rng, spawn
from uad.data.synthetic.traffic import Movers, Objects, step_movers

# s: the expert looks this far ahead at crossing pedestrians (its rollouts and, in closed loop, its warm-up)
EXPERT_ANTICIPATION = 2.0
PIECE_LENGTH = 4.5  # m: in closed loop, longer moving footprints enter the corridor tests as pieces this long
EXPERT_FORESIGHT = 3.0  # s of other vehicles' future footprints its rollouts see (the plan's horizon)
RELEVANT_RANGE = 80.0  # m: objects further from every mover cannot enter a corridor test (50 m look-ahead)
FAR_AWAY = 1e6  # m: where vehicles that have left the town are put for the corridor tests
FUTURE_STEP = 0.5  # s between the future footprints of other vehicles the expert foresees
FUTURE_MARGIN = 0.5  # m added each side of a foreseen footprint (the body turns between two copies)
FUTURE_RANGE = 50.0  # m: the vehicles whose future the expert foresees


class TownWorld:
    def __init__(
        self,
        seed: int,
        index: int,
        variation: int = 0,
        yield_time: float = 2.0,
        reactive: bool = True,
        crossers: int = 0,
    ):
        rng = np.random.default_rng([int(seed), int(index)])
        self.reactive = bool(reactive)
        self.network = generate_network(rng)
        ego = plan_ego(self.network, rng)
        extra = crossers_rng(seed, index, variation)
        spawned = spawn(self.network, rng, ego.route, ego.v_init, ego.v0, 0 if variation else crossers, extra)
        self.buildings, self.building_colours = generate_buildings(self.network, rng)
        if variation:
            other = np.random.default_rng([int(seed), int(index), int(variation)])
            spawned = spawn(self.network, other, ego.route, ego.v_init, ego.v0, crossers, extra)
        self.name = f"town-{seed}-{index:04d}" + (f"-v{variation}" if variation else "")
        self.route = ego.route
        self.raster = map_raster(self.network)
        self.labels, self.sizes, self.colours = spawned.actors.arrays()
        self.names = [CLASSES[int(c)] for c in self.labels]
        vehicles = spawned.vehicles
        self.v_ids = np.array([v[0] for v in vehicles], dtype=np.int64)
        self.movers = Movers(
            *pad_paths([v[1] for v in vehicles] + [ego.route.path]),
            ego.route.path.step,
            front=np.append(self.sizes[self.v_ids, 0] / 2, EGO_CENTER_AHEAD + EGO_LENGTH / 2),
            width=np.append(
                np.minimum(self.sizes[self.v_ids, 1], SQUEEZE_WIDTH if reactive else np.inf), EGO_WIDTH
            ),
            v0=np.array([v[4] for v in vehicles] + [ego.v0]),
            s=np.array([v[2] for v in vehicles] + [0.0]),
            v=np.array([v[3] for v in vehicles] + [ego.v_init]),
            stop_s=np.array([v[5] for v in vehicles] + [np.inf]),
            stop_time=np.array([v[6] for v in vehicles] + [0.0]),
        )
        # in closed loop a vehicle at the end of its path leaves the town (its path ends at the map's
        # edge or after a 20 s scene's worth of driving; standing there it would block a lane for good)
        self.path_end = np.array([v[1].length - 0.5 if reactive else np.inf for v in vehicles])
        self.w_ids = np.array([w[0] for w in spawned.walkers], dtype=np.int64)
        self.walkers = ReactiveWalkers([w[1] for w in spawned.walkers], -WARMUP, yield_time, reactive)
        if reactive:
            self.walkers.mark_route_crossers(ego.route.path)
        paths = [(v[1], self.movers.width[i]) for i, v in enumerate(vehicles)] + [(ego.route.path, EGO_WIDTH)]
        statics = [s for s in spawned.statics if not (reactive and self._lane_blocker(s, paths))]
        self.absent = sorted({s[0] for s in spawned.statics} - {s[0] for s in statics})
        self.s_ids = np.array([s[0] for s in statics], dtype=np.int64)
        self.static_xy = np.array([s[1:3] for s in statics]).reshape(-1, 2)
        self.static_yaw = np.array([s[3] for s in statics])
        self._objects_layout(spawned.actors.names)
        self.time = -WARMUP
        self.tracker = RouteTracker(ego.route)
        xy, yaw = self.movers.pose()
        self.ego_pose = (float(xy[-1, 0]), float(xy[-1, 1]), float(yaw[-1]))  # LiDAR origin, world
        self.ego_speed = float(ego.v_init)
        self.ego_accel = self.ego_yaw_rate = 0.0  # backward differences over the last step (CAN bus)
        self.tracker.update(self.ego_pose[:2])

    def _lane_blocker(self, static: tuple, paths: list) -> bool:
        a, x, y, yaw = static
        if CLASS_TO_GROUP[self.names[a]] != "vehicle":
            return False
        return blocks_a_lane((x, y), yaw, self.sizes[a, 0], self.sizes[a, 1], paths)

    def _objects_layout(self, names: list) -> None:
        """Per-object constants of `traffic.Objects`, rows: vehicles, the ego, walkers, statics."""
        groups = np.array([GROUP_REASON[CLASS_TO_GROUP[n]] for n in names], dtype=np.int64)
        v, w, s = self.v_ids, self.w_ids, self.s_ids
        self._length = np.concatenate([self.sizes[v, 0], [EGO_LENGTH], self.sizes[w, 0], self.sizes[s, 0]])
        self._width = np.concatenate([self.sizes[v, 1], [EGO_WIDTH], self.sizes[w, 1], self.sizes[s, 1]])
        self._group = np.concatenate([groups[v], [1], groups[w], groups[s]])
        self._mover = np.full(len(self._group), -1)
        self._mover[: len(v) + 1] = np.arange(len(v) + 1)
        self._static = np.zeros(len(self._group), dtype=bool)
        self._static[len(v) + 1 + len(w) :] = True

    # ---- state -------------------------------------------------------------------------------
    def actor_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World centre [A, 2], yaw [A] and speed [A] of every actor (rows = actor ids; NaN = absent)."""
        n = len(self.labels)
        xy, yaw, speed = np.zeros((n, 2)), np.zeros(n), np.zeros(n)
        m_xy, m_yaw = self.movers.pose()
        xy[self.v_ids], yaw[self.v_ids], speed[self.v_ids] = m_xy[:-1], m_yaw[:-1], self.movers.v[:-1]
        xy[self.v_ids[self.gone(self.movers)]] = np.nan
        xy[self.w_ids], yaw[self.w_ids], speed[self.w_ids] = self.walkers.state()
        xy[self.s_ids], yaw[self.s_ids] = self.static_xy, self.static_yaw
        xy[self.absent] = np.nan
        return xy, yaw, speed

    def gone(self, movers: Movers) -> np.ndarray:
        """bool [V]: the vehicles that have left the town (reached the end of their path)."""
        return movers.s[:-1] >= self.path_end

    def ego_box(self, pose=None) -> np.ndarray:
        """The ego body [5] (centre x, y, length, width, yaw) in the world."""
        x, y, yaw = self.ego_pose if pose is None else pose
        c = (x + EGO_CENTER_AHEAD * math.cos(yaw), y + EGO_CENTER_AHEAD * math.sin(yaw))
        return np.array([c[0], c[1], EGO_LENGTH, EGO_WIDTH, yaw])

    # ---- stepping ----------------------------------------------------------------------------
    def step(self) -> None:
        """Advance the other actors by DT around the ego's current pose (the caller then moves it)."""
        self._step(self.movers, self.walkers, self.ego_pose, self.ego_speed)
        self.time += DT

    def step_as_expert(self) -> None:
        """Warm-up: the ego is the town's expert (its IDM mover on the route), as in the open-loop data;
        in closed loop (`reactive`) it anticipates crossing pedestrians and foresees other vehicles as
        the expert's plans do, so the car is not handed over already too close to a pedestrian stepping
        into its lane or inside a junction a car is entering."""
        ahead = EXPERT_ANTICIPATION if self.reactive else 0.0
        self._step(self.movers, self.walkers, None, None, ahead, EXPERT_FORESIGHT if self.reactive else 0.0)
        xy, yaw = self.movers.pose()
        self.set_ego((xy[-1, 0], xy[-1, 1], yaw[-1]), self.movers.v[-1])
        self.time += DT

    def set_ego(self, pose: tuple, speed: float) -> None:
        """Place the ego (LiDAR origin, world) after a step; accel and yaw rate by backward differences."""
        pose = tuple(float(v) for v in pose)
        dyaw = math.remainder(pose[2] - self.ego_pose[2], 2 * math.pi)
        self.ego_accel, self.ego_yaw_rate = (float(speed) - self.ego_speed) / DT, dyaw / DT
        self.ego_pose, self.ego_speed = pose, float(speed)
        self.tracker.update(self.ego_pose[:2])

    def _step(
        self,
        movers: Movers,
        walkers: ReactiveWalkers,
        ego_pose,
        ego_speed,
        anticipate: float = 0.0,
        foresee: float = 0.0,
        body_offset=None,
    ) -> None:
        """One IDM + walker step; ego_pose None = the ego row is an IDM mover (expert, rollouts).
        `anticipate` > 0 stretches every crossing pedestrian's footprint over where it walks in that
        many seconds (IDM only sees what is in the corridor now, so a pedestrian stepping into the
        lane from the far side would be seen too late); `foresee` > 0 adds where every vehicle ahead
        of the ego will be on its path within that many seconds (`_with_futures`)."""
        external = ego_pose is not None
        if external:  # the ego row follows the actual ego: its arc length and speed
            movers.s[-1], movers.v[-1] = self.tracker.s, ego_speed
        xy, yaw = movers.pose()
        centre = xy.copy()
        centre[:-1][self.gone(movers)] = FAR_AWAY  # nothing sees a vehicle that has left
        if ego_pose is not None:
            centre[-1], yaw = self.ego_box(ego_pose)[:2], np.append(yaw[:-1], ego_pose[2])
        else:
            centre[-1] += EGO_CENTER_AHEAD * np.array([math.cos(yaw[-1]), math.sin(yaw[-1])])
            ego_pose, ego_speed = (float(xy[-1, 0]), float(xy[-1, 1]), float(yaw[-1])), float(movers.v[-1])
            if body_offset is not None:
                centre[-1] += body_offset[:2]
                yaw = np.append(yaw[:-1], yaw[-1] + body_offset[2])
        w_xy, w_yaw, w_speed = walkers.state()
        length = self._length
        if anticipate > 0 and walkers.n:
            reach = np.where(walkers.crossing(), w_speed * anticipate, 0.0)  # (P,)
            w_xy = w_xy + 0.5 * reach[:, None] * np.stack([np.cos(w_yaw), np.sin(w_yaw)], 1)
            rows = len(self.v_ids) + 1 + np.arange(walkers.n)
            length = length.copy()
            length[rows] = length[rows] + reach
        objects = Objects(
            xy=np.concatenate([centre, w_xy, self.static_xy]),
            yaw=np.concatenate([yaw, w_yaw, self.static_yaw]),
            length=length,
            width=self._width,
            speed=np.concatenate([movers.v, w_speed, np.zeros(len(self.s_ids))]),
            group=self._group,
            mover=self._mover,
            static=self._static,
        )
        if foresee > 0:
            objects = self._with_futures(objects, movers, ego_pose, foresee)
        if self.reactive:
            objects = split_long(objects)
        objects = near_movers(objects, xy)
        ego_s = self.tracker.s if external else float(movers.s[-1])
        step_movers(movers, objects, DT)
        walkers.advance(DT, ego_pose, ego_speed, ego_s)

    def _with_futures(self, objects: Objects, movers: Movers, ego_pose, horizon: float) -> Objects:
        """`objects` plus, for every moving vehicle near the ego and not behind it, where it will be on
        its own path at its current speed within `horizon` seconds: one footprint per FUTURE_STEP,
        widened by 2 FUTURE_MARGIN (the body turns between two copies). Only the ego's row sees them (`Objects.seen_by`): they are
        the expert's foresight, not traffic. The corridor test sees footprints now; a car that comes
        fast from a side road into the junction the ego turns through, or a bus whose body sweeps
        across the next lane in a tight turn, is then seen while the ego can still wait outside its
        way (in a crossing conflict the ego yields)."""
        v = len(self.v_ids)
        rel = objects.xy[:v] - np.array(ego_pose[:2])
        along = rel @ np.array([math.cos(ego_pose[2]), math.sin(ego_pose[2])])
        near = (rel**2).sum(1) < FUTURE_RANGE**2
        rows = np.flatnonzero((movers.v[:-1] > 0.5) & (along > 0) & near & ~self.gone(movers))
        if not len(rows):
            return objects
        steps = int(horizon / FUTURE_STEP + 1e-9)
        xy, yaw = [], []
        for t in np.arange(1, steps + 1) * FUTURE_STEP:
            p, h = movers.pose(movers.s + movers.v * t)
            xy.append(p[rows])
            yaw.append(h[rows])
        rep = np.tile(rows, steps)
        j = len(objects.xy)
        seen_by = (
            np.full(j + len(rep), -1)
            if objects.seen_by is None
            else np.append(objects.seen_by, np.zeros(len(rep), int))
        )
        seen_by[j:] = len(movers.s) - 1  # the ego's row
        return Objects(
            xy=np.concatenate([objects.xy, *xy]),
            yaw=np.concatenate([objects.yaw, *yaw]),
            length=np.concatenate([objects.length, objects.length[rep]]),
            width=np.concatenate([objects.width, objects.width[rep] + 2 * FUTURE_MARGIN]),
            speed=np.concatenate([objects.speed, objects.speed[rep]]),
            group=np.concatenate([objects.group, objects.group[rep]]),
            mover=np.concatenate([objects.mover, objects.mover[rep]]),
            static=np.concatenate([objects.static, objects.static[rep]]),
            seen_by=seen_by,
        )

    def expert_rollout(self, steps: int, every: int, anticipate: float = EXPERT_ANTICIPATION) -> np.ndarray:
        """The town expert's future from now (privileged): a copy of the world runs `steps` steps with
        the ego as the IDM mover on its route from its current arc length and speed; returns the ego's
        world positions [steps // every, 2] every `every` steps. The rollout's ego anticipates crossing
        pedestrians by `anticipate` seconds (see `_step`)."""
        m = self.movers
        movers = replace(m, s=m.s.copy(), v=m.v.copy(), stop_s=m.stop_s.copy(), stop_time=m.stop_time.copy())
        walkers = self.walkers.copy()
        movers.s[-1], movers.v[-1] = self.tracker.s, self.ego_speed
        # the rollout's ego body stands where the car stands, not on its path: what the other movers
        # see of it must be the real car, or a car waiting for the real one waits for ever
        xy, yaw = movers.pose()
        actual = self.ego_box()
        path_centre = xy[-1] + EGO_CENTER_AHEAD * np.array([math.cos(yaw[-1]), math.sin(yaw[-1])])
        offset = (*(actual[:2] - path_centre), math.remainder(actual[4] - yaw[-1], 2 * math.pi))
        out = []
        for i in range(1, steps + 1):
            self._step(movers, walkers, None, None, anticipate, EXPERT_FORESIGHT, np.array(offset))
            if i % every == 0:
                out.append(movers.pose()[0][-1].copy())
        return np.array(out)


def near_movers(objects: Objects, mover_xy: np.ndarray, radius: float = RELEVANT_RANGE) -> Objects:
    """The objects within `radius` of some mover: the corridor tests look 50 m ahead along a path,
    so nothing further can block or slow a mover, and dropping it changes no result (the tests are
    per object), only the cost (movers x look-ahead points x objects)."""
    d2 = ((objects.xy[:, None] - mover_xy[None]) ** 2).sum(-1).min(1)  # (J,)
    keep = np.flatnonzero(d2 < radius**2)
    if len(keep) == len(d2):
        return objects
    return Objects(**{k: None if v is None else v[keep] for k, v in vars(objects).items()})


def split_long(objects: Objects, piece: float = PIECE_LENGTH) -> Objects:
    """Each moving footprint longer than `piece` as rigid pieces of at most that length along its
    axis (same mover, yaw and speed). The corridor test measures an object from its centre, which for
    an 11 m bus swinging through a tight turn misses the corner that sweeps into the next lane."""
    count = np.where(objects.static, 1, np.ceil(objects.length / piece - 1e-9).astype(int)).clip(min=1)
    if (count == 1).all():
        return objects
    rows = np.repeat(np.arange(len(count)), count)
    k = np.concatenate([np.arange(c) for c in count])  # piece index within its object
    n = count[rows]
    part = objects.length[rows] / n
    offset = (k + 0.5) * part - 0.5 * objects.length[rows]  # piece centre along the axis
    yaw = objects.yaw[rows]
    out = {name: None if value is None else value[rows] for name, value in vars(objects).items()}
    out["xy"] = objects.xy[rows] + offset[:, None] * np.stack([np.cos(yaw), np.sin(yaw)], 1)
    out["length"] = part
    return Objects(**out)
