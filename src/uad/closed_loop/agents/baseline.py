"""A non-visual baseline (`uad.baselines`) as a closed-loop agent: its `predict` on the batch."""

from __future__ import annotations

import numpy as np
import torch

from uad.closed_loop.agents.base import Agent


class BaselineAgent(Agent):
    def __init__(self, baseline, target_distance: float | None = None):
        """`target_distance`: the look-ahead of the target points it was fitted on (if it reads them)."""
        self.baseline = baseline
        self.name, self.title, self.reads = baseline.name, baseline.title, tuple(baseline.reads)
        if "target_point" in self.reads:
            if target_distance is None:
                raise ValueError(f"closed loop: baseline {self.name!r} reads target_point: give its distance")
            self.target_distance = float(target_distance)

    def plan(self, batch: dict) -> np.ndarray:
        with torch.no_grad():
            return self.baseline.predict(batch)[0].detach().cpu().double().numpy()
