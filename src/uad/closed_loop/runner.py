"""One closed-loop route: the world at 10 Hz, the agent at 2 Hz, one controller, one bicycle model.

Per route: build the town (`TownWorld`), run the warm-up with the town's expert driving (recording the
history frames the agent's queue needs), hand the car to the agent, then loop: every `plan_every`
steps sense and plan (the plan is kept in world coordinates), every step re-express the plan in the
current frame, run the controller, step the other actors around the ego, move the ego with the
bicycle model and check the criteria, until the route ends. Everything is seeded by the route, so a
run is a pure function of (agent, route set, config); wall time is split into render, model and
simulation for the benchmark line.
"""

from __future__ import annotations

import math
import time
from contextlib import contextmanager
from dataclasses import dataclass, field, fields

import numpy as np
import torch

from uad.closed_loop.command import END_MARGIN, LOOKAHEAD, route_command
from uad.closed_loop.controller import ControllerConfig, TrajectoryController
from uad.closed_loop.monitor import RouteMonitor, ScoreConfig
from uad.closed_loop.observation import Observer, ego_status
from uad.closed_loop.routes import RouteSpec
from uad.closed_loop.score import RouteResult
from uad.closed_loop.situations import departs, route_situations
from uad.closed_loop.vehicle import BicycleModel, VehicleConfig
from uad.closed_loop.world import TownWorld
from uad.data.batch import EGO_STATUS_FIELDS
from uad.data.synthetic.simulation import DT, WARMUP
from uad.data.synthetic.target_point import route_target
from uad.data.synthetic.targets import to_frame

AGENT_STATUS = ("step", "interval", "no_accel")


@dataclass
class ClosedLoopConfig:
    plan_every: int = 5  # simulation steps (10 Hz) per planning tick: UAD plans at 2 Hz
    yield_time: float = 2.0  # s: pedestrians wait at the kerb for an ego closer than this
    render_range: float = 100.0  # m: actors drawn by the cameras (as the data)
    command_lookahead: float = LOOKAHEAD  # m (uad.closed_loop.command)
    command_end_margin: float = END_MARGIN  # m
    # torch threads while the agent plans (0 = leave torch's setting). One thread: a batch of one at the
    # synthetic size gains little from two, and on a busy 2-core machine two spinning threads made a
    # forward 100x slower (measured: 28 ms on one thread, 3-4 s on two)
    torch_threads: int = 1
    # the acceleration and yaw rate in the agent's ego status: `step`, backward differences over the last
    # 0.1 s step (a CAN bus, the default); `interval`, over the last planning interval (smooth, as the
    # open-loop data's derivative of the IDM speed); `no_accel`, acceleration 0 (a probe of what feeding
    # back the agent's own braking does, docs/closed_loop.md)
    agent_status: str = "step"
    vehicle: VehicleConfig = field(default_factory=VehicleConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    score: ScoreConfig = field(default_factory=ScoreConfig)

    @classmethod
    def from_dict(cls, d: dict | None) -> ClosedLoopConfig:
        d = dict(d or {})
        nested = {"vehicle": VehicleConfig, "controller": ControllerConfig, "score": ScoreConfig}
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ValueError(f"closed loop config: unknown key(s) {unknown}; known: {sorted(known)}")
        for key, sub in nested.items():
            if key in d:
                names = {f.name for f in fields(sub)}
                bad = sorted(set(d[key]) - names)
                if bad:
                    raise ValueError(
                        f"closed loop config: unknown key(s) {key}.{bad}; known: {sorted(names)}"
                    )
                d[key] = sub(**d[key])
        return cls(**d)

    def __post_init__(self):
        if self.agent_status not in AGENT_STATUS:
            raise ValueError(
                f"closed loop config: agent_status={self.agent_status!r} is not one of {list(AGENT_STATUS)}"
            )


@contextmanager
def torch_threads(count: int):
    before = torch.get_num_threads()
    if count > 0 and count != before:
        torch.set_num_threads(count)
    try:
        yield
    finally:
        if count > 0 and count != before:
            torch.set_num_threads(before)


def smoothed_status(world, last_tick, interval: float, status: np.ndarray) -> np.ndarray:
    """Ego status with acceleration and yaw rate over the last planning interval, for the departure
    share (and the agent, with `agent_status=interval`): the controller's 10 Hz throttle / brake
    alternation makes the one-step values noisy (the open-loop data differentiate the smooth IDM
    speed), and 3 s of a noisy acceleration is metres."""
    if last_tick is None:
        return status
    speed, yaw = world.ego_speed, world.ego_pose[2]
    return ego_status(
        speed, (speed - last_tick[0]) / interval, math.remainder(yaw - last_tick[1], 2 * math.pi) / interval
    )


def agent_status(kind: str, step_status: np.ndarray, interval_status: np.ndarray) -> np.ndarray:
    """The ego status the agent is handed (`ClosedLoopConfig.agent_status`)."""
    if kind == "interval":
        return interval_status
    status = step_status.copy()
    if kind == "no_accel":
        status[[EGO_STATUS_FIELDS.index("ax"), EGO_STATUS_FIELDS.index("ay")]] = 0.0
    return status


def to_world(points: np.ndarray, pose: tuple) -> np.ndarray:
    """Planning-frame points [..., 2] of `pose` -> world (inverse of `targets.to_frame`)."""
    a = pose[2] - math.pi / 2
    p = np.asarray(points, dtype=np.float64)
    return np.stack(
        [
            pose[0] + math.cos(a) * p[..., 0] - math.sin(a) * p[..., 1],
            pose[1] + math.sin(a) * p[..., 0] + math.cos(a) * p[..., 1],
        ],
        -1,
    )


def tick_record(
    time_s: float, status: np.ndarray, command: int, plan: np.ndarray, waypoint_dt: float
) -> dict:
    """One planning tick for the route JSON: time, the agent's speed / acceleration / yaw rate and
    command, its plan (planning frame) and the plan's speed per step."""
    f = EGO_STATUS_FIELDS.index
    steps = np.diff(np.vstack([np.zeros((1, 2)), plan]), axis=0)
    return {
        "t": round(float(time_s), 2),
        "speed": round(float(status[f("speed")]), 3),
        "accel": round(float(status[f("ay")]), 3),
        "yaw_rate": round(float(status[f("yaw_rate")]), 4),
        "command": int(command),
        "plan": np.round(plan, 3).tolist(),
        "plan_speed": np.round(np.linalg.norm(steps, axis=1) / waypoint_dt, 3).tolist(),
    }


def check_plan(plan, agent) -> np.ndarray:
    """The plan as float64 [T, 2], rounded to 1 mm: float noise of the order of CPU kernel choices
    (1e-6 m) must not change a run (a closed-loop run is chaotic: tiny differences can grow)."""
    plan = np.asarray(plan, dtype=np.float64)
    if plan.ndim != 2 or plan.shape[1] != 2 or len(plan) < 1:
        raise ValueError(f"agent {agent.name!r} returned a plan of shape {plan.shape}, expected [T, 2]")
    if not np.isfinite(plan).all():
        raise ValueError(f"agent {agent.name!r} returned a non-finite plan: {plan.tolist()}")
    return np.round(plan, 3)


def run_route(
    agent, spec: RouteSpec, config: ClosedLoopConfig | None = None, recorder=None, recording=None
) -> RouteResult:
    """Drive `agent` on one route; `recorder` draws the animation, `recording` (a `DriveRecording`)
    labels every tick with its teacher, may hand ticks to it, disturbs the control and logs the drive."""
    cfg = config or ClosedLoopConfig()
    timing = {"render": 0.0, "model": 0.0, "simulation": 0.0, "animation": 0.0, "ticks": 0}
    statuses, plans = [], []  # per tick, for the departure share (uad.closed_loop.situations)
    ticks = []  # per tick, what the agent saw and planned (the route JSON's `ticks`)
    start = time.perf_counter()
    world = TownWorld(spec.seed, spec.index, spec.variation, cfg.yield_time, crossers=spec.crossers)
    observer = Observer(agent.image_size, agent.queue_length, agent.reads_images, cfg.render_range, agent.rig)
    warm = int(round(WARMUP / DT))
    history = {warm - k * cfg.plan_every for k in range(1, agent.queue_length)}  # steps at -0.5 s, -1 s, ...
    for i in range(warm):
        if i in history:
            t = time.perf_counter()
            observer.record(world)
            timing["render"] -= t - time.perf_counter()
        world.step_as_expert()
    model = BicycleModel(cfg.vehicle)
    state = model.state_at_origin(*world.ego_pose, world.ego_speed)
    controller = TrajectoryController(cfg.controller, cfg.vehicle)
    agent.reset(world if agent.privileged else None)
    if recording is not None:
        recording.start(world, spec, warm, cfg.plan_every, cfg.yield_time, agent.name)
    monitor = RouteMonitor(world, spec.length, cfg.score)
    situations = route_situations(world, monitor.start, spec.length)
    step, end, last_tick = 0, None, None
    timing["simulation"] += time.perf_counter() - start - timing["render"]
    while end is None:
        now = step * DT
        if step % cfg.plan_every == 0:
            t0 = time.perf_counter()
            observer.record(world)
            t1 = time.perf_counter()
            command = route_command(
                world.route.turns, world.tracker.s, cfg.command_lookahead, cfg.command_end_margin
            )
            status = ego_status(world.ego_speed, world.ego_accel, world.ego_yaw_rate)
            smooth = smoothed_status(world, last_tick, cfg.plan_every * DT, status)
            seen = agent_status(cfg.agent_status, status, smooth)
            target = None
            if agent.target_distance is not None:
                target = route_target(world.route, world.tracker.s, world.ego_pose, agent.target_distance)
            batch = observer.batch(seen, command, target)
            with torch_threads(cfg.torch_threads):
                plan = check_plan(agent.plan(batch), agent)
                if recording is not None:
                    plan = recording.tick(world, step, plan, command, seen)
            statuses.append(smooth)
            last_tick = (world.ego_speed, world.ego_pose[2])
            plans.append(plan)
            ticks.append(tick_record(now, seen, command, plan, cfg.controller.waypoint_dt))
            t2 = time.perf_counter()
            plan_world, origin, plan_time = to_world(plan, world.ego_pose), world.ego_pose, now
            if recorder is not None:
                recorder.frame(world, plan_world, monitor, command, now)
            timing["render"] += t1 - t0
            timing["model"] += t2 - t1
            timing["animation"] += time.perf_counter() - t2
            timing["ticks"] += 1
        t3 = time.perf_counter()
        pose = world.ego_pose
        control = controller.step(
            to_frame(plan_world, pose),
            world.ego_speed,
            DT,
            now - plan_time,
            to_frame(np.array(origin[:2]), pose),
        )
        if recording is not None:
            control = recording.control(now, control, world.ego_speed)
        world.step()
        state = model.step(state, control, DT)
        world.set_ego(model.origin_pose(state), state.speed)
        if recording is not None:
            recording.step(world)
        end = monitor.update(world, now + DT)
        step += 1
        timing["simulation"] += time.perf_counter() - t3
    timing["total"] = time.perf_counter() - start
    if recorder is not None:
        recorder.frame(world, plan_world, monitor, command, step * DT)
    result = monitor.result(spec.name, agent.name, timing)
    result.situations = situations
    result.ticks = ticks
    if len({len(p) for p in plans}) == 1:
        result.departure_share = float(departs(np.stack(statuses), np.stack(plans)).mean())
    return result
