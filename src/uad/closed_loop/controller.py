"""From a planned trajectory to (steer, throttle, brake): the one controller of every closed-loop agent.

A plan is what a planner outputs (DESIGN.md §2): T waypoints, `waypoint_dt` apart, where the
planning-frame origin will be, expressed in a vehicle frame (x right, y forward). Planners run at
2 Hz and the car at 10 Hz, so the controller is handed the plan re-expressed in the *current* frame,
the point where the plan started (`origin`) and the time since (`elapsed`); a CARLA agent that
replans every tick passes origin (0, 0) and elapsed 0.

- Longitudinal (as the PID agents of TransFuser / ST-P3 / VAD): the planned speed is the plan's arc
  length over the window [elapsed, elapsed + speed_horizon] divided by its duration; a PID on
  (planned - current speed) gives throttle when positive and brake when negative; a planned speed
  under `stop_speed` brakes fully and clears the integrator, so a stop plan holds the car.
- Lateral: pure pursuit from the rear axle towards the point of the plan `lookahead` metres away
  (lookahead = min + gain * speed, clipped), the plan continued straight past its end so that a short
  (slowing) plan still points somewhere; wheel angle = atan(2 L sin(alpha) / lookahead), steer =
  -angle / max_steer (CARLA sign: +1 right). A plan shorter than `min_plan_length` keeps the wheel
  straight.

It needs the vehicle's wheelbase, maximum wheel angle and rear-axle offset (`VehicleConfig`), nothing
of the town.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from uad.closed_loop.vehicle import Control, VehicleConfig


@dataclass
class ControllerConfig:
    waypoint_dt: float = 0.5  # s between plan waypoints (UAD: 6 x 0.5 s)
    lookahead_min: float = 3.0  # m, pure-pursuit look-ahead at standstill
    lookahead_gain: float = 0.6  # s, look-ahead grows by this times the speed
    lookahead_max: float = 12.0  # m
    min_plan_length: float = 0.5  # m: a shorter plan gives no heading (wheel straight)
    speed_horizon: float = 1.0  # s, window of the plan that sets the planned speed
    stop_speed: float = 0.3  # m/s: a planned speed below this brakes fully (hold)
    kp: float = 0.6  # throttle per m/s of speed error
    ki: float = 0.15  # throttle per (m/s)*s of integrated error
    kd: float = 0.02  # throttle per m/s^2 of error change
    integral_limit: float = 3.0  # anti wind-up bound on the integrated error, (m/s)*s
    max_throttle: float = 0.8
    brake_gain: float = 0.6  # brake per unit of negative PID output
    brake_deadband: float = 0.05  # negative PID output below this coasts instead of braking

    def __post_init__(self):
        for name in ("waypoint_dt", "lookahead_min", "lookahead_max", "speed_horizon", "max_throttle"):
            if not getattr(self, name) > 0:
                raise ValueError(f"controller: {name} must be > 0, got {getattr(self, name)}")
        if self.lookahead_max < self.lookahead_min:
            raise ValueError(
                f"controller: lookahead_max ({self.lookahead_max}) < lookahead_min ({self.lookahead_min})"
            )


def planned_speed(points: np.ndarray, waypoint_dt: float, start: float, horizon: float) -> float:
    """Speed of a plan over [start, start + horizon] s; points [M, 2] at times 0, dt, ..., (M-1) dt."""
    times = np.arange(len(points)) * waypoint_dt
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
    t0 = min(max(start, 0.0), times[-1])
    t1 = min(t0 + horizon, times[-1])
    if t1 - t0 < 1e-6:  # past the plan's end: its last segment's speed
        return float(arc[-1] - arc[-2]) / waypoint_dt if len(arc) > 1 else 0.0
    return float(np.interp(t1, times, arc) - np.interp(t0, times, arc)) / (t1 - t0)


def pursuit_target(points: np.ndarray, rear: np.ndarray, lookahead: float) -> np.ndarray | None:
    """The first point of the polyline (continued straight past its end), after the point nearest the
    origin, at distance `lookahead` from the rear axle (the nearest point itself when it is further);
    None for a degenerate polyline. Analytic per segment, so a wild plan costs nothing extra."""
    seg = np.diff(points, axis=0)
    lengths = np.linalg.norm(seg, axis=1)
    keep = lengths > 1e-6
    if not keep.any():
        return None
    starts, seg, lengths = points[:-1][keep], seg[keep], lengths[keep]
    u = np.clip(-(starts * seg).sum(1) / lengths**2, 0.0, 1.0)  # nearest point to the origin (0, 0)
    first = int(np.argmin(np.linalg.norm(starts + u[:, None] * seg, axis=1)))
    a = starts[first] + u[first] * seg[first]
    if np.linalg.norm(a - rear) >= lookahead:
        return a
    pieces = [(a, starts[first] + seg[first] - a, False)] + [
        (starts[i], seg[i], False) for i in range(first + 1, len(seg))
    ]
    pieces.append((points[-1], seg[-1] / lengths[-1], True))  # the straight continuation (a ray)
    for origin, d, ray in pieces:
        if ray or np.linalg.norm(origin + d - rear) >= lookahead:
            w = origin - rear  # |w + t d| = lookahead, the larger root (w is inside the circle)
            qa, qb, qc = d @ d, 2.0 * d @ w, w @ w - lookahead**2
            if qa < 1e-12:
                continue
            t = (-qb + math.sqrt(max(qb * qb - 4 * qa * qc, 0.0))) / (2 * qa)
            return origin + t * d
    return points[-1]


class TrajectoryController:
    """Stateful (PID memory): call `reset()` at the start of a route."""

    def __init__(self, config: ControllerConfig | None = None, vehicle: VehicleConfig | None = None):
        self.config = config or ControllerConfig()
        self.vehicle = vehicle or VehicleConfig()
        self.reset()

    def reset(self) -> None:
        self.integral, self.last_error = 0.0, None
        self.last_target: np.ndarray | None = None
        self.last_speed_target = 0.0

    def step(self, plan, speed: float, dt: float, elapsed: float = 0.0, origin=(0.0, 0.0)) -> Control:
        """plan [T, 2] (current vehicle frame), current speed (m/s), control period dt (s), time since
        the plan was made and where it started (current frame) -> Control."""
        cfg = self.config
        points = np.concatenate([np.asarray(origin, dtype=np.float64)[None], np.asarray(plan, np.float64)])
        target_speed = planned_speed(points, cfg.waypoint_dt, elapsed, cfg.speed_horizon)
        self.last_speed_target = target_speed
        steer = self._steer(points, speed)
        if target_speed < cfg.stop_speed:
            self.integral, self.last_error = 0.0, None
            return Control(steer, 0.0, 1.0)
        error = target_speed - speed
        self.integral = float(np.clip(self.integral + error * dt, -cfg.integral_limit, cfg.integral_limit))
        derivative = 0.0 if self.last_error is None else (error - self.last_error) / dt
        self.last_error = error
        u = cfg.kp * error + cfg.ki * self.integral + cfg.kd * derivative
        throttle = min(max(u, 0.0), cfg.max_throttle)
        brake = min(cfg.brake_gain * -u, 1.0) if u < -cfg.brake_deadband else 0.0
        return Control(steer, throttle, brake)

    def _steer(self, points: np.ndarray, speed: float) -> float:
        cfg, veh = self.config, self.vehicle
        if np.linalg.norm(np.diff(points, axis=0), axis=1).sum() < cfg.min_plan_length:
            self.last_target = None
            return 0.0
        lookahead = min(
            max(cfg.lookahead_min + cfg.lookahead_gain * speed, cfg.lookahead_min), cfg.lookahead_max
        )
        rear = np.array([0.0, -veh.rear_axle_offset])
        target = pursuit_target(points, rear, lookahead)
        self.last_target = target
        if target is None:
            return 0.0
        dx, dy = target - rear
        alpha = math.atan2(-dx, dy)  # counter-clockwise angle of the target from the heading (left > 0)
        wheel = math.atan2(2.0 * veh.wheelbase * math.sin(alpha), math.hypot(dx, dy))
        return min(max(-wheel / veh.max_steer, -1.0), 1.0)
