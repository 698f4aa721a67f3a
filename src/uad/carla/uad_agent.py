"""The UAD agent of the CARLA leaderboard 1.0 (loaded by path: `--agent=<this file>`).

`leaderboard_evaluator.py --agent=src/uad/carla/uad_agent.py --agent-config=<ckpt, run dir or YAML>`
imports this module, calls `get_entry_point()` and builds the class it names with the agent config;
the base's constructor calls `setup`. With the leaderboard on the path the class subclasses its
`AutonomousAgent`; without it, the stand-in of `uad.carla.base_agent` (same method names), so that
the agent is built and stepped in tests on sensor dicts in the leaderboard's format.

Per simulator tick (20 Hz on the leaderboard): the pose from the compass and the GNSS, filtered with
the speedometer (the leaderboard's GNSS is noisy; `uad.carla.gnss.PositionFilter`), the speed from
the speedometer; every `plan_interval` (0.5 s) the current cameras join the queue, the route command
comes from the global plan (`uad.carla.global_plan`) and the model plans through the closed-loop
`UADAgent`; between plans the last plan is held in world coordinates and handed to the one
closed-loop controller re-expressed in the current frame, with its origin and age, as the town does.
`ego_status` is speed, acceleration and yaw rate by backward differences over the last 0.1 s (the
town's 10 Hz step) of the speedometer and the compass. With `raw_log` set, the agent also records
a raw log (docs/raw_logs.md, `uad.carla.raw_log`): poses and CAN every tick, camera frames every
`raw_log_interval`.
"""

from __future__ import annotations

import math
from collections import deque

import carla
import numpy as np
import torch

from uad.carla.agent_config import load_agent_config
from uad.carla.global_plan import RoutePlan
from uad.carla.gnss import PositionFilter
from uad.carla.raw_log import RawLogRecorder
from uad.carla.sensing import SensorBatcher
from uad.carla.sensor_rig import rig_sensors
from uad.closed_loop.agents.uad import UADAgent
from uad.closed_loop.controller import TrajectoryController
from uad.closed_loop.observation import ego_status
from uad.closed_loop.runner import check_plan, to_world
from uad.data.rig import load_rig
from uad.data.synthetic.targets import to_frame
from uad.geometry import STRAIGHT

try:
    from leaderboard.autoagents.autonomous_agent import AutonomousAgent, Track
except ImportError:  # no leaderboard on the path: the documented stand-in
    from uad.carla.base_agent import AutonomousAgent, Track

STATUS_WINDOW = 0.1  # s over which acceleration and yaw rate are differenced (the town's step)
FIRST_DT = 0.05  # s, control period assumed at the first tick (the leaderboard's 20 Hz)


def get_entry_point() -> str:
    return "UADLeaderboardAgent"


class UADLeaderboardAgent(AutonomousAgent):
    def setup(self, path_to_conf_file: str) -> None:
        self.track = Track.SENSORS
        self.config = cfg = load_agent_config(path_to_conf_file)
        self.rig = load_rig(cfg.rig)
        device = cfg.device if cfg.device != "auto" else ("cuda" if torch.cuda.is_available() else "cpu")
        self.planner = UADAgent(cfg.ckpt_path, cfg.queue_length, device=device)
        if self.planner.target_distance is not None:
            raise ValueError(
                f"carla agent: checkpoint {cfg.ckpt_path} reads the route's target point "
                "(model.use_target_point=true), which this agent does not give yet: drive it in the town"
            )
        position = PositionFilter(cfg.gnss_gain, cfg.vehicle.rear_axle_offset)
        self.sensing = SensorBatcher(
            self.rig, self.planner.image_size, self.planner.queue_length, cfg.lat_ref, cfg.lon_ref, position
        )
        self.controller = TrajectoryController(cfg.controller, cfg.vehicle)
        self.route: RoutePlan | None = None
        self.history: deque = deque(maxlen=8)  # (timestamp, speed, yaw) of the last ticks
        self.plan_world = self.plan_origin = self.plan_time = self.last_time = None
        self.last_batch, self.last_command = None, None  # what the model saw last (for logs and tests)
        self.raw_log = RawLogRecorder(cfg.raw_log, self.rig, cfg.raw_log_interval) if cfg.raw_log else None

    def sensors(self) -> list[dict]:
        """The rig's cameras, and GNSS + IMU at the planning-frame origin, and the speedometer."""
        return rig_sensors(self.rig)

    def set_global_plan(self, global_plan_gps: list, global_plan_world_coord: list) -> None:
        """The full (not downsampled) GPS route becomes the route the command is read from."""
        super().set_global_plan(global_plan_gps, global_plan_world_coord)
        self.route = RoutePlan(global_plan_gps, self.config.lat_ref, self.config.lon_ref)

    def run_step(self, input_data: dict, timestamp: float) -> carla.VehicleControl:
        timestamp = float(timestamp)
        pose = self.sensing.pose(input_data, timestamp)
        speed = max(self.sensing.speed(input_data), 0.0)  # the agent never reverses
        self.history.append((timestamp, speed, pose[2]))
        if self.raw_log is not None:
            self.raw_log.write(input_data, timestamp, pose)
        if self.plan_time is None or timestamp - self.plan_time >= self.config.plan_interval - 1e-6:
            self.sensing.record(input_data, pose)
            command = self.route.command(pose) if self.route is not None else STRAIGHT
            batch = self.sensing.batch(ego_status(speed, *self.rates()), command)
            plan = check_plan(self.planner.plan(batch), self.planner)  # (T, 2) planning frame
            self.plan_world, self.plan_origin, self.plan_time = to_world(plan, pose), pose, timestamp
            self.last_batch, self.last_command = batch, command
        dt = FIRST_DT if self.last_time is None else max(timestamp - self.last_time, 1e-3)
        self.last_time = timestamp
        control = self.controller.step(
            to_frame(self.plan_world, pose),
            speed,
            dt,
            timestamp - self.plan_time,
            to_frame(np.array(self.plan_origin[:2]), pose),
        ).clipped()
        return carla.VehicleControl(steer=control.steer, throttle=control.throttle, brake=control.brake)

    def rates(self) -> tuple[float, float]:
        """(acceleration m/s^2, yaw rate rad/s) between now and the tick STATUS_WINDOW before."""
        now_t, now_v, now_yaw = self.history[-1]
        older = [h for h in self.history if h[0] <= now_t - STATUS_WINDOW + 1e-6]
        if not older:
            return 0.0, 0.0
        t, v, yaw = older[-1]
        span = now_t - t
        return (now_v - v) / span, math.remainder(now_yaw - yaw, 2 * math.pi) / span

    def destroy(self) -> None:
        if self.raw_log is not None:
            self.raw_log.close()
        self.planner = self.sensing = self.raw_log = None
