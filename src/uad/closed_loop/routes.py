"""Route sets: fixed lists of routes on held-out towns, each with at least one turn at a junction.

A route is (town seed, scene index, length): the town and the expert route of open-loop scene
(seed, index) (`TownWorld`), driven for `length` metres from where the agent takes over. A route set
scans indices upward from `first_index` and keeps the first `count` whose route turns left or right
at a junction between 40 m (past the warm-up) and 10 m before its end, so every route has a
manoeuvre the command announces. Seeds of the data splits (1001 / 2002 / 3003 by default) are
refused: a closed-loop town must be one no model was fitted or selected on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uad.data.synthetic.dataset import DEFAULT_SEEDS
from uad.data.synthetic.expert import plan_ego
from uad.data.synthetic.roads import LEFT_TURN, RIGHT_TURN, generate_network

TURN_WINDOW = (40.0, 10.0)  # a turn must start past 40 m and before length - 10 m


@dataclass(frozen=True)
class RouteSpec:
    name: str
    seed: int
    index: int
    length: float
    variation: int = 0  # > 0: the same route with other traffic (TownWorld)
    turns: tuple = ()  # kinds of the turns within the scored length, in order (for the report)
    crossers: int = 0  # extra walkers crossing the route (TownWorld; recovery drives on training towns)


@dataclass
class RouteSetConfig:
    town_seed: int = 4004
    count: int = 10
    length: float = 250.0  # m per route
    first_index: int = 0
    min_turns: int = 1  # left/right turns within the scored part
    variations: int = 1  # traffic variations per route (1 = the town's own traffic)
    reserved_seeds: tuple = tuple(DEFAULT_SEEDS.values())

    def __post_init__(self):
        if int(self.town_seed) in {int(s) for s in self.reserved_seeds}:
            raise ValueError(
                f"routes: town_seed {self.town_seed} is a data split seed {list(self.reserved_seeds)}; "
                "closed-loop towns must be held out"
            )
        if self.count < 1 or self.variations < 1:
            raise ValueError(
                f"routes: count and variations must be >= 1, got {self.count}, {self.variations}"
            )
        if self.length <= sum(TURN_WINDOW):
            raise ValueError(f"routes: length must be > {sum(TURN_WINDOW)} m, got {self.length}")


def route_turns(seed: int, index: int, length: float) -> tuple[str, ...]:
    """Kinds of the left/right turns of scene (seed, index)'s route inside the turn window."""
    rng = np.random.default_rng([int(seed), int(index)])
    route = plan_ego(generate_network(rng), rng).route
    lo, hi = TURN_WINDOW[0], length - TURN_WINDOW[1]
    return tuple(kind for a, _, kind in route.turns if kind in (LEFT_TURN, RIGHT_TURN) and lo <= a <= hi)


def build_route_set(config: RouteSetConfig, limit: int = 1000) -> list[RouteSpec]:
    """The route set of a config, in order (scan stops after `limit` indices)."""
    routes, index = [], int(config.first_index)
    while len(routes) < config.count * config.variations:
        if index >= config.first_index + limit:
            raise RuntimeError(
                f"routes: fewer than {config.count} routes with turns in {limit} scenes of seed {config.town_seed}"
            )
        turns = route_turns(config.town_seed, index, config.length)
        if len(turns) >= config.min_turns:
            for v in range(config.variations):
                name = f"{config.town_seed}-{index:03d}" + (f"-v{v}" if v else "")
                routes.append(RouteSpec(name, int(config.town_seed), index, float(config.length), v, turns))
        index += 1
    return routes
