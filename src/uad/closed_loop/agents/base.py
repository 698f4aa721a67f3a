"""The one agent interface of closed loop (DESIGN.md §11): the batch in, a plan out.

Every planning tick (2 Hz) an agent gets what a car has, the batch of DESIGN.md §3 with only
`MODEL_INPUT_KEYS` (and only the keys it `reads`, so a non-visual agent costs no rendering), and
returns a trajectory [T, 2] in the planning frame. A privileged agent (the expert) is also handed the
world at `reset`. The plan goes through the same controller for every agent.
"""

from __future__ import annotations

import numpy as np

from uad.data.batch import MODEL_INPUT_KEYS


class Agent:
    name: str = ""  # key in the tables and file names
    title: str = ""  # row name
    reads: tuple[str, ...] = MODEL_INPUT_KEYS  # batch keys the agent may read
    privileged: bool = False  # reads the world (the expert)
    image_size: tuple[int, int] = (64, 112)  # camera resolution it was trained on (when it reads images)
    queue_length: int = 2  # frames per batch (current + history, 0.5 s apart)
    rig = "nuscenes"  # the cameras it was trained with (a conf/rig/ name, a rig YAML or its mapping)
    target_distance: float | None = None  # m: the route's target point it reads (None: it reads none)

    def reset(self, world=None) -> None:
        """Start of a route; `world` only for privileged agents."""

    def plan(self, batch: dict) -> np.ndarray:
        raise NotImplementedError

    @property
    def reads_images(self) -> bool:
        return "images" in self.reads
