"""What every non-visual baseline is: a planner of the batch contract that reads no camera.

A baseline reads only the keys it names in `reads` (besides the GT it is fitted on), so that each
model row of a table can be set beside the baseline that reads exactly the model's non-camera inputs
(DESIGN.md §8): a model's win over it must come from the cameras. The same objects serve as
closed-loop agents: `predict` takes a collated batch without any GT key.
"""

from __future__ import annotations

import torch

from uad.data.batch import NUM_FUTURE_STEPS

# what `fit` reads on top of `reads`: the split's expert trajectories
FIT_KEYS = ("gt_traj", "gt_traj_mask")


class Baseline:
    """`fit(inputs) -> self` on the train split's planning inputs, then `predict(batch) -> [B, T, 2]`.

    `inputs` is a dict of whole-split tensors (`planning_inputs()` of a data source): ego_motion
    [S, Q, 4, 4], ego_status [S, 6], command [S], gt_traj [S, T, 2], gt_traj_mask [S, T].
    """

    name: str = ""  # registry key (`uad.baselines.BASELINES`)
    title: str = ""  # row name in the tables
    reads: tuple[str, ...] = ()  # the batch keys `predict` reads
    learned: bool = False  # fitted by gradient descent (a same-input baseline of a model)
    description: str = ""  # what it does, for the tables' legend

    def __init__(self, num_steps: int = NUM_FUTURE_STEPS):
        self.num_steps = int(num_steps)

    def fit(self, inputs: dict, seed: int = 0) -> Baseline:
        """No-op for a baseline that learns nothing."""
        return self

    def predict(self, batch: dict) -> torch.Tensor:
        raise NotImplementedError

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass

    def inputs_of(self, batch: dict, extra: tuple[str, ...] = ()) -> dict:
        """The keys this baseline may read, or a KeyError naming the missing one."""
        keys = (*self.reads, *extra)
        missing = [k for k in keys if k not in batch]
        if missing:
            raise KeyError(
                f"baseline {self.name!r} reads {list(keys)}; the batch has no {missing} (keys: {sorted(batch)})"
            )
        return {k: batch[k] for k in keys}

    def check_steps(self, gt_traj: torch.Tensor) -> None:
        if gt_traj.shape[1] != self.num_steps:
            raise ValueError(
                f"baseline {self.name!r} expects {self.num_steps} steps, gt_traj has {gt_traj.shape[1]}"
            )

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r}, reads={self.reads})"
