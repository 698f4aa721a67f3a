"""Per-command mean trajectory: the "does the model use the cameras at all" row of every table.

Fitted on the train split: for each command and step, the mean of `gt_traj` over the valid steps.
It sees only the command, so a planner that perceives the scene must beat it. A command never seen
in training falls back to the all-command mean of that step (0 where no step was ever valid).
"""

from __future__ import annotations

import torch

from uad.baselines.base import FIT_KEYS, Baseline
from uad.geometry.driving import COMMAND_NAMES


class MeanTrajectoryBaseline(Baseline):
    name = "mean_trajectory"
    title = "Mean trajectory"
    reads = ("command",)
    description = "per-command mean of the train split"

    def __init__(self, num_steps: int = 6):
        super().__init__(num_steps)
        self.sums = torch.zeros(len(COMMAND_NAMES), num_steps, 2, dtype=torch.float64)
        self.counts = torch.zeros(len(COMMAND_NAMES), num_steps, dtype=torch.float64)

    def fit(self, inputs: dict, seed: int = 0) -> MeanTrajectoryBaseline:
        """Accumulate gt_traj [S, T, 2] over the valid steps (gt_traj_mask [S, T]) per command [S]."""
        data = self.inputs_of(inputs, FIT_KEYS)
        traj, mask, command = data["gt_traj"], data["gt_traj_mask"], data["command"].long()
        self.check_steps(traj)
        valid = (mask > 0).double()  # (S, T)
        onehot = torch.nn.functional.one_hot(command, len(COMMAND_NAMES)).double()  # (S, 3)
        self.sums += torch.einsum("bc,bt,btd->ctd", onehot, valid, traj.double())
        self.counts += torch.einsum("bc,bt->ct", onehot, valid)
        return self

    @property
    def mean(self) -> torch.Tensor:
        """[3, T, 2] mean trajectory per command (RIGHT, LEFT, STRAIGHT)."""
        overall = self.sums.sum(0) / self.counts.sum(0).clamp(min=1)[:, None]  # (T, 2)
        per_command = self.sums / self.counts.clamp(min=1)[..., None]
        return torch.where(self.counts[..., None] > 0, per_command, overall).float()

    def predict(self, batch: dict) -> torch.Tensor:
        command = self.inputs_of(batch)["command"].long()
        return self.mean.to(command.device)[command]  # (B, T, 2)

    def state_dict(self) -> dict:
        return {"sums": self.sums.clone(), "counts": self.counts.clone()}

    def load_state_dict(self, state: dict) -> None:
        if state["sums"].shape != self.sums.shape:
            raise ValueError(
                f"baseline state has shape {tuple(state['sums'].shape)}, expected {tuple(self.sums.shape)}"
            )
        self.sums, self.counts = state["sums"].double(), state["counts"].double()
