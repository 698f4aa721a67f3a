"""The expert agent: the town's own expert, planning from the world state (privileged).

Its plan is what the town's expert would do from here: a copy of the world runs 3 s ahead with the
ego as the IDM mover on its route, starting from the ego's actual arc length and speed, and the ego's
positions every 0.5 s are the plan (the route's lane centre, so the controller also pulls the car
back into its lane). It then drives through the same controller as every other agent: its score is
the upper bound of what the route set allows, not a replay.
"""

from __future__ import annotations

import numpy as np

from uad.closed_loop.agents.base import Agent
from uad.data.synthetic.simulation import DT, KEYFRAME_EVERY
from uad.data.synthetic.targets import to_frame


class ExpertAgent(Agent):
    name, title, reads, privileged = "expert", "Expert (privileged)", (), True

    def __init__(self, num_steps: int = 6):
        self.num_steps = int(num_steps)
        self.world = None

    def reset(self, world=None) -> None:
        if world is None:
            raise ValueError("expert agent: it reads the world; reset(world) must be given one")
        self.world = world

    def plan(self, batch: dict) -> np.ndarray:
        future = self.world.expert_rollout(self.num_steps * KEYFRAME_EVERY, KEYFRAME_EVERY)  # (T, 2) world
        assert abs(KEYFRAME_EVERY * DT - 0.5) < 1e-9
        return to_frame(future, self.world.ego_pose)
