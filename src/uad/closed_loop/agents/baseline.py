"""A non-visual baseline (`uad.baselines`) as a closed-loop agent: its `predict` on the batch."""

from __future__ import annotations

import numpy as np
import torch

from uad.closed_loop.agents.base import Agent


class BaselineAgent(Agent):
    def __init__(self, baseline):
        self.baseline = baseline
        self.name, self.title, self.reads = baseline.name, baseline.title, tuple(baseline.reads)

    def plan(self, batch: dict) -> np.ndarray:
        with torch.no_grad():
            return self.baseline.predict(batch)[0].detach().cpu().double().numpy()
