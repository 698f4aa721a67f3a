"""Kinematic bicycle model: what moves the ego in closed loop, from (steer, throttle, brake).

The state is the rear-axle position (x, y) in a world frame (x east, y north), the heading yaw
(counter-clockwise from +x), the speed and the front-wheel angle. Per step the wheel angle moves
towards the commanded one at most `max_steer_rate`, the acceleration is `throttle * max_accel -
brake * max_decel` (the brake wins a tie, the car never rolls backwards), and the pose advances along
the exact circular arc of the new speed and wheel angle. Steer follows CARLA: +1 is full right, so a
future CARLA agent sends the controller's output unchanged. Nothing here knows about the town.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass
class VehicleConfig:
    """Geometry and limits of the ego car (defaults: a mid-size car, UniAD's 4.084 m x 1.85 m box)."""

    wheelbase: float = 2.7  # m, rear to front axle
    max_steer: float = 0.7  # rad, front-wheel angle at steer = +-1
    max_steer_rate: float = 2.0  # rad/s the wheels turn at most
    max_accel: float = 3.0  # m/s^2 at full throttle
    max_decel: float = 8.0  # m/s^2 at full brake
    max_speed: float = 20.0  # m/s
    rear_axle_offset: float = 0.94  # m from the rear axle forward to the planning-frame origin (LiDAR)

    def __post_init__(self):
        for name in ("wheelbase", "max_steer", "max_steer_rate", "max_accel", "max_decel", "max_speed"):
            if not getattr(self, name) > 0:
                raise ValueError(f"vehicle: {name} must be > 0, got {getattr(self, name)}")
        if not 0 < self.max_steer < math.pi / 2:
            raise ValueError(f"vehicle: max_steer must be in (0, pi/2) rad, got {self.max_steer}")


@dataclass
class Control:
    """One actuation command: steer in [-1, 1] (+1 right), throttle and brake in [0, 1]."""

    steer: float = 0.0
    throttle: float = 0.0
    brake: float = 0.0

    def clipped(self) -> Control:
        return Control(
            min(max(self.steer, -1.0), 1.0), min(max(self.throttle, 0.0), 1.0), min(max(self.brake, 0.0), 1.0)
        )


@dataclass
class VehicleState:
    x: float  # rear axle, world frame (m)
    y: float
    yaw: float  # rad, counter-clockwise from +x
    speed: float = 0.0  # m/s, >= 0
    wheel: float = 0.0  # front-wheel angle (rad, counter-clockwise = left)
    accel: float = 0.0  # m/s^2 of the last step (what a CAN bus reports)
    yaw_rate: float = 0.0  # rad/s of the last step


class BicycleModel:
    def __init__(self, config: VehicleConfig | None = None):
        self.config = config or VehicleConfig()

    def origin_pose(self, state: VehicleState) -> tuple[float, float, float]:
        """World (x, y, yaw) of the planning-frame origin, `rear_axle_offset` ahead of the rear axle."""
        d = self.config.rear_axle_offset
        return state.x + d * math.cos(state.yaw), state.y + d * math.sin(state.yaw), state.yaw

    def state_at_origin(self, x: float, y: float, yaw: float, speed: float = 0.0) -> VehicleState:
        """The state whose planning-frame origin is at (x, y) with heading yaw."""
        d = self.config.rear_axle_offset
        return VehicleState(x - d * math.cos(yaw), y - d * math.sin(yaw), yaw, float(speed))

    def step(self, state: VehicleState, control: Control, dt: float) -> VehicleState:
        cfg, c = self.config, control.clipped()
        target = -c.steer * cfg.max_steer  # CARLA steer > 0 turns right = clockwise
        turn = max(-cfg.max_steer_rate * dt, min(cfg.max_steer_rate * dt, target - state.wheel))
        wheel = state.wheel + turn
        accel = c.throttle * cfg.max_accel if c.brake <= 0.0 else -c.brake * cfg.max_decel
        speed = min(max(state.speed + accel * dt, 0.0), cfg.max_speed)
        accel = (speed - state.speed) / dt
        # exact arc at the step's mean speed and the new wheel angle
        dist = 0.5 * (state.speed + speed) * dt
        curvature = math.tan(wheel) / cfg.wheelbase
        dyaw = dist * curvature
        if abs(dyaw) < 1e-9:
            dx, dy = dist * math.cos(state.yaw), dist * math.sin(state.yaw)
        else:
            radius = 1.0 / curvature
            dx = radius * (math.sin(state.yaw + dyaw) - math.sin(state.yaw))
            dy = radius * (math.cos(state.yaw) - math.cos(state.yaw + dyaw))
        return VehicleState(state.x + dx, state.y + dy, state.yaw + dyaw, speed, wheel, accel, dyaw / dt)
