"""Disturbances injected into a drive to record recoveries (DART-style noise; DESIGN.md §11).

While the expert drives through the controller, a `Disturber` overrides or perturbs the controller's
output in episodes, with clean driving between them:

- `steer`: a constant offset added to the steering for a short while (the car drifts off the lane
  centre and turns away from the lane's heading: lateral and heading offsets);
- `speed`: throttle or brake held for a while (too fast, too slow);
- `stop`: full brake to a stand, held there, then a slow start (throttle capped) on whatever road it
  is: the states the data never show, standing on a free road with the expert setting off.

Every tick is still labelled with the expert's plan from the actual state, so the disturbed stretches
and the corrections after them are the recovery samples. The schedule is a pure function of the
route's random stream (`rng`), so a drive is reproducible.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from uad.closed_loop.vehicle import Control

KINDS = ("steer", "speed", "stop")


def _interval(name: str, value) -> tuple[float, float]:
    lo, hi = (float(v) for v in value)
    if not 0 <= lo <= hi:
        raise ValueError(f"disturbance: {name} must be [low, high] with 0 <= low <= high, got {list(value)}")
    return lo, hi


@dataclass
class DisturbanceConfig:
    gap: tuple = (1.0, 3.0)  # s of clean driving before each episode (uniform)
    weights: dict = field(default_factory=lambda: {"steer": 0.6, "speed": 0.2, "stop": 0.2})
    steer: tuple = (0.1, 0.35)  # |steer offset| (steer units, +-1 = full lock), sign at random
    steer_time: tuple = (0.5, 1.5)  # s
    throttle: tuple = (0.4, 0.8)  # throttle held in a `speed` episode that speeds up
    brake: tuple = (0.1, 0.35)  # brake held in a `speed` episode that slows down
    speed_time: tuple = (0.5, 2.0)  # s
    stop_hold: tuple = (0.5, 4.0)  # s standing still before the start
    start_throttle: tuple = (0.1, 0.3)  # throttle cap while setting off again
    start_time: tuple = (1.0, 3.0)  # s of the capped start

    def __post_init__(self):
        for name in ("gap", "steer", "steer_time", "throttle", "brake", "speed_time", "stop_hold"):
            setattr(self, name, _interval(name, getattr(self, name)))
        self.start_throttle = _interval("start_throttle", self.start_throttle)
        self.start_time = _interval("start_time", self.start_time)
        weights = dict(self.weights)
        unknown = sorted(set(weights) - set(KINDS))
        if unknown or any(float(w) < 0 for w in weights.values()) or sum(weights.values()) <= 0:
            raise ValueError(
                f"disturbance: weights must map {list(KINDS)} to non-negative numbers with a positive "
                f"sum, got {weights}"
            )
        self.weights = {k: float(weights.get(k, 0.0)) for k in KINDS}


class Disturber:
    """Per-route state machine: `apply(time, control, speed)` at every 10 Hz step."""

    def __init__(self, config: DisturbanceConfig, rng: np.random.Generator):
        self.config, self.rng = config, rng
        self.kind: str | None = None  # the episode under way, None between episodes
        self.phase = ""  # stop episodes: "brake" -> "hold" -> "start"
        self.events: list[dict] = []  # one per episode: kind, start time, parameters
        self.next_start = self._draw(config.gap)
        self.until = 0.0

    def _draw(self, interval: tuple) -> float:
        return float(self.rng.uniform(*interval))

    def _begin(self, time: float) -> None:
        cfg = self.config
        kinds = list(KINDS)
        p = np.array([cfg.weights[k] for k in kinds])
        self.kind = kinds[int(self.rng.choice(len(kinds), p=p / p.sum()))]
        event = {"kind": self.kind, "time": round(time, 2)}
        if self.kind == "steer":
            self.value = self._draw(cfg.steer) * (1.0 if self.rng.random() < 0.5 else -1.0)
            self.until = time + self._draw(cfg.steer_time)
        elif self.kind == "speed":
            self.faster = bool(self.rng.random() < 0.5)
            self.value = self._draw(cfg.throttle if self.faster else cfg.brake)
            self.until = time + self._draw(cfg.speed_time)
            event["faster"] = self.faster
        else:
            self.phase, self.hold, self.value = (
                "brake",
                self._draw(cfg.stop_hold),
                self._draw(cfg.start_throttle),
            )
            self.start_time = self._draw(cfg.start_time)
        event["value"] = round(float(self.value), 3)
        self.events.append(event)

    def _end(self, time: float) -> None:
        self.kind, self.phase = None, ""
        self.next_start = time + self._draw(self.config.gap)

    def apply(self, time: float, control: Control, speed: float) -> Control:
        """The control that moves the car at `time` (s since take-over), given the controller's."""
        if self.kind is None and time >= self.next_start:
            self._begin(time)
        if self.kind == "steer":
            out = Control(control.steer + self.value, control.throttle, control.brake)
        elif self.kind == "speed":
            out = (
                Control(control.steer, self.value, 0.0)
                if self.faster
                else Control(control.steer, 0.0, self.value)
            )
        elif self.kind == "stop":
            out = self._stop(time, control, speed)
        else:
            return control
        if self.kind != "stop" and time >= self.until:
            self._end(time)
        return out

    def _stop(self, time: float, control: Control, speed: float) -> Control:
        if self.phase == "brake" and speed < 0.05:
            self.phase, self.until = "hold", time + self.hold
        if self.phase == "hold" and time >= self.until:
            self.phase, self.until = "start", time + self.start_time
        if self.phase == "start":
            if time >= self.until:
                self._end(time)
                return control
            return Control(control.steer, min(control.throttle, self.value), control.brake)
        return Control(control.steer, 0.0, 1.0)
