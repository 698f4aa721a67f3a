"""Closed loop (DESIGN.md §11): the synthetic town as a simulator, and a leaderboard-style driving score.

Town-independent parts (a CARLA agent reuses them): `vehicle` (kinematic bicycle), `controller`
(plan -> steer / throttle / brake), `tracking` (how closely the controller follows a reference plan),
`score` (leaderboard-1.0 route completion, penalties, driving score), `agents` (the one agent
interface: the batch in, a plan out; expert, baselines, UAD).

Town parts: `world` (a stepping simulator built from the town's pieces, actors reacting to the ego),
`walkers` (pedestrians that wait for the ego), `passable` (no lane blocked for good), `tracker`
(where the ego is on its route), `command` (the route command and its agreement with the open-loop
one), `routes` (held-out route sets), `observation` (the agent's batch, rendered from the actual pose),
`collision` and `monitor` (per-step criteria), `situations` (departures from ego-state extrapolation),
`runner` (one route), `evaluate` (agents x routes), `report` and `animation` (outputs), `app` (config).
"""

from uad.closed_loop.controller import ControllerConfig, TrajectoryController
from uad.closed_loop.runner import ClosedLoopConfig, run_route
from uad.closed_loop.score import PENALTIES, RouteResult, route_score, summarize
from uad.closed_loop.vehicle import BicycleModel, Control, VehicleConfig, VehicleState

__all__ = [
    "PENALTIES",
    "BicycleModel",
    "ClosedLoopConfig",
    "Control",
    "ControllerConfig",
    "RouteResult",
    "TrajectoryController",
    "VehicleConfig",
    "VehicleState",
    "route_score",
    "run_route",
    "summarize",
]
