"""The ground-contact stop gives way after holding a standing car for long: a creep, as CARLA agents
do when stuck.

The stop (`uad.model.ground_contact`) holds the car while a contact lies on its path. A contact that
never clears (a car parked half in the lane, a wrong contact the head keeps seeing from the same
standstill) holds it for good, and the route ends blocked. `StopRelease` counts the planning ticks the
car has stood with its plan cut by the stop; after `hold_ticks` of them it drives the plan the head
made without the stop for `creep_ticks`, then heeds the stop again. Closed loop only: an open-loop
sample has no past ticks.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class StopRelease:
    hold_ticks: int = 20  # planning ticks (0.5 s each at sim.plan_every=5) standing, held by the stop
    creep_ticks: int = 4  # ticks the plan without the stop is driven after them
    stand_speed: float = 0.5  # m/s: slower than this the car stands
    _held: int = field(default=0, init=False, repr=False)
    _creep: int = field(default=0, init=False, repr=False)

    def __post_init__(self):
        if self.hold_ticks < 1 or self.creep_ticks < 1 or not self.stand_speed > 0:
            raise ValueError(
                f"uad_stop_release: hold_ticks={self.hold_ticks} and creep_ticks={self.creep_ticks} must be "
                f">= 1 and stand_speed={self.stand_speed} > 0"
            )

    def reset(self) -> None:
        """Start of a route."""
        self._held, self._creep = 0, 0

    def choose(self, stopped: np.ndarray, unstopped: np.ndarray, speed: float) -> np.ndarray:
        """The plan to drive this tick: `stopped` (the stop's cut of `unstopped`) unless the car has stood
        held for `hold_ticks`, then `unstopped` for `creep_ticks`."""
        if self._creep > 0:
            self._creep -= 1
            return unstopped
        held = speed < self.stand_speed and not np.array_equal(stopped, unstopped)
        self._held = self._held + 1 if held else 0
        if self._held < self.hold_ticks:
            return stopped
        self._held, self._creep = 0, self.creep_ticks - 1
        return unstopped
