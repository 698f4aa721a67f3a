"""Stand-in for the leaderboard's `AutonomousAgent` when the leaderboard is not on the path.

The leaderboard (carla-simulator/leaderboard) is not on PyPI, so `uad_agent.py` subclasses this when
`leaderboard.autoagents.autonomous_agent` cannot be imported: the tests and a plain Python session
can then build and step the agent. It has the 1.0 base's constructor and method names (`setup`,
`sensors`, `run_step`, `destroy`, `set_global_plan`, `track`, `_global_plan`); it has no sensor
interface and no `__call__` (the leaderboard's tick loop), and `set_global_plan` stores the plan as
given where the real one stores a downsampled copy (the UAD agent reads the full plan it is handed).
"""

from __future__ import annotations

from enum import Enum


class Track(Enum):
    SENSORS = "SENSORS"
    MAP = "MAP"


class AutonomousAgent:
    def __init__(self, path_to_conf_file: str):
        self.track = Track.SENSORS
        self._global_plan = None
        self._global_plan_world_coord = None
        self.setup(path_to_conf_file)

    def setup(self, path_to_conf_file: str) -> None:
        pass

    def sensors(self) -> list[dict]:
        return []

    def run_step(self, input_data: dict, timestamp: float):
        raise NotImplementedError

    def destroy(self) -> None:
        pass

    def set_global_plan(self, global_plan_gps: list, global_plan_world_coord: list) -> None:
        self._global_plan, self._global_plan_world_coord = global_plan_gps, global_plan_world_coord
