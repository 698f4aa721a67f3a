"""A recorder attached to the closed-loop runner: the drive as training data (DESIGN.md §11).

`DriveRecording` rides along `run_route`. At every planning tick it labels the state with the
teacher's plan from the ego's actual state (the privileged expert; without a teacher the driving
agent's own plan, which is the expert's when the expert drives), and in a share `mix` of the ticks
hands the car to that label (DAgger's beta); at every 10 Hz step it may disturb the control
(`Disturber`) and logs the ego's pose and speed. The episode it returns is a key, not pixels: the
town (seed, index, variation), the ego's pose and speed after every step and, per tick, the label,
the route command and the ego status the agent was handed. The town is a pure function of that key,
so `uad.data.synthetic.driven` replays it and renders each tick with the dataset's own renderer.
"""

from __future__ import annotations

import numpy as np

from uad.closed_loop.disturbance import Disturber
from uad.closed_loop.vehicle import Control


class DriveRecording:
    def __init__(
        self,
        teacher=None,
        disturber: Disturber | None = None,
        mix: float = 0.0,
        rng=None,
        takeover_distance: float = float("inf"),
    ):
        if not 0.0 <= float(mix) <= 1.0:
            raise ValueError(f"drive recording: mix must be in [0, 1], got {mix}")
        if mix > 0 and teacher is None:
            raise ValueError("drive recording: mix > 0 hands ticks to a teacher, but none is given")
        self.teacher, self.disturber, self.mix = teacher, disturber, float(mix)
        self.takeover_distance = float(takeover_distance)
        self.rng = rng if rng is not None else np.random.default_rng(0)
        self.poses: list[list[float]] = []
        self.ticks: list[dict] = []

    def start(self, world, spec, warmup_steps: int, plan_every: int, yield_time: float, driver: str) -> None:
        """At the take-over: the episode's key and the teacher's world."""
        if self.teacher is not None:
            self.teacher.reset(world)
        self.header = {
            "name": spec.name,
            "seed": int(spec.seed),
            "index": int(spec.index),
            "variation": int(spec.variation),
            **({"crossers": int(spec.crossers)} if spec.crossers else {}),  # absent = 0 (earlier rounds)
            "length": float(spec.length),
            "yield_time": float(yield_time),
            "warmup_steps": int(warmup_steps),
            "plan_every": int(plan_every),
            "driver": driver,
            "teacher": self.teacher.name if self.teacher is not None else driver,
            "mix": self.mix,
        }

    def tick(self, world, step: int, plan: np.ndarray, command: int, status: np.ndarray) -> np.ndarray:
        """Label this tick; returns the plan that drives it: the label in a `mix` share of the ticks,
        and whenever the car is more than `takeover_distance` from its route (a safety driver: the
        states worth learning from are near the route, not on the grass)."""
        label = plan if self.teacher is None else np.round(np.asarray(self.teacher.plan(None), np.float64), 3)
        draw = self.rng.random()  # drawn every tick, so the stream does not depend on the take-overs
        far = world.tracker.distance > self.takeover_distance
        teacher_drives = self.teacher is not None and (draw < self.mix or far)
        self.ticks.append(
            {
                "step": int(step),
                "label": np.asarray(label, np.float64).tolist(),
                "command": int(command),
                "status": np.asarray(status, np.float64).tolist(),
                "teacher_drives": bool(teacher_drives),
            }
        )
        return label if teacher_drives else plan

    def control(self, time: float, control: Control, speed: float) -> Control:
        return control if self.disturber is None else self.disturber.apply(time, control, speed)

    def step(self, world) -> None:
        self.poses.append([*world.ego_pose, world.ego_speed])

    def episode(self, result) -> dict:
        """The recorded drive (JSON-ready; floats round-trip exactly) with how the route ended."""
        return {
            **self.header,
            "poses": self.poses,
            "ticks": self.ticks,
            "events": list(self.disturber.events) if self.disturber is not None else [],
            "end": result.end,
            "ds": round(float(result.score["ds"]), 4),
        }
