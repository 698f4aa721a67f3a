"""Constant velocity: extrapolate the last 0.5 s of ego motion, nothing learned.

Waypoint t (t = 1..T, 0.5 s apart, the queue's spacing) is t times the last displacement
`-ego_motion[:, -2, :2, 3]`: a straight line along the last chord, no turn-rate extrapolation, so on
a curve it drifts to the outside. With a one-frame queue (or at a scene start, where the queue
repeats the first frame) the prediction is standing still.
"""

from __future__ import annotations

import torch

from uad.baselines.base import Baseline
from uad.baselines.features import last_displacement


class ConstantVelocityBaseline(Baseline):
    name = "constant_velocity"
    title = "Constant velocity"
    reads = ("ego_motion",)
    description = "last 0.5 s of motion extrapolated, nothing learned"

    def predict(self, batch: dict) -> torch.Tensor:
        ego_motion = self.inputs_of(batch)["ego_motion"]
        step = last_displacement(ego_motion)  # (B, 2)
        t = torch.arange(1, self.num_steps + 1, dtype=step.dtype, device=step.device)  # (T,)
        return t[None, :, None] * step[:, None, :]  # (B, T, 2)
