"""Recovery data: the expert driven through the controller with disturbances, on training towns.

`RecoveryConfig` (the data option `data.dataset.recovery`) names the routes (a training town seed,
scene indices apart from the clean split's, routes with a turn), the share of disturbed episodes and
the noise (`DisturbanceConfig`). `recovery_round(config)` drives them (the expert plans from the
actual state at every tick, and that plan is the label; the `Disturber` perturbs what the car does)
and writes one drive round (`uad.data.synthetic.driven`) into `dir`, named by a hash of the config and
of `RECORDING_VERSION`; a second call with the same config reads the file instead of driving.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np

from uad.closed_loop.disturbance import DisturbanceConfig, Disturber
from uad.closed_loop.parallel import map_routes
from uad.closed_loop.recording import DriveRecording
from uad.closed_loop.routes import RouteSetConfig, build_route_set
from uad.closed_loop.runner import ClosedLoopConfig, run_route

RECORDING_VERSION = 1  # bump when a change of the town, expert or controller changes recorded drives


@dataclass
class RecoveryConfig:
    episodes: int = 0  # drives to record (0 = no recovery data)
    town_seed: int = 1001  # a training town seed (the data's train split seed)
    first_index: int = 1000  # first scene index scanned (the clean train split uses 0 ... 47)
    length: float = 150.0  # m per drive
    min_turns: int = 1  # left/right turns a drive's route must hold
    crossers: int = 0  # extra walkers crossing each drive's route (as `data.dataset.crossers`)
    share: float = 1.0  # share of disturbed drives (the rest: the expert through the controller, clean)
    seed: int = 0  # stream of the disturbances (with the route)
    workers: int = 2  # drives recorded in parallel processes (same files as serial)
    dir: str = "logs/driven"  # where the round file is kept
    disturbance: DisturbanceConfig = field(default_factory=DisturbanceConfig)

    def __post_init__(self):
        if isinstance(self.disturbance, dict):
            self.disturbance = DisturbanceConfig(**self.disturbance)
        if self.episodes < 0 or not 0.0 <= self.share <= 1.0:
            raise ValueError(
                f"recovery: need episodes >= 0 and share in [0, 1], got {self.episodes}, {self.share}"
            )
        if self.crossers < 0:
            raise ValueError(f"recovery: crossers must be >= 0, got {self.crossers}")

    def key(self) -> str:
        spec = {k: v for k, v in asdict(self).items() if k not in ("workers", "dir")}
        if not self.crossers:
            del spec["crossers"]  # the round files recorded before the option keep their names
        text = json.dumps({"version": RECORDING_VERSION, **spec}, sort_keys=True, default=list)
        return hashlib.sha1(text.encode()).hexdigest()[:12]

    def path(self) -> Path:
        return Path(self.dir) / f"recovery-{self.key()}.json"


def recovery_routes(config: RecoveryConfig) -> list:
    routes = RouteSetConfig(
        town_seed=config.town_seed,
        count=config.episodes,
        length=config.length,
        first_index=config.first_index,
        min_turns=config.min_turns,
        reserved_seeds=(),
    )
    specs = build_route_set(routes, limit=50 * config.episodes + 100)
    return [replace(spec, crossers=config.crossers) for spec in specs]


def record_drive(spec, config: RecoveryConfig, sim: ClosedLoopConfig) -> dict:
    """One recovery episode: the expert drives `spec` with (or, outside `share`, without) disturbances."""
    from uad.closed_loop.agents import ExpertAgent

    rng = np.random.default_rng([int(config.seed), int(spec.seed), int(spec.index)])
    disturbed = rng.random() < config.share
    recording = DriveRecording(disturber=Disturber(config.disturbance, rng) if disturbed else None)
    result = run_route(ExpertAgent(), spec, sim, recording=recording)
    return recording.episode(result)


def recovery_round(config: RecoveryConfig, sim: ClosedLoopConfig | None = None, log=print) -> Path:
    """The round file of `config`, recorded now unless it exists."""
    from uad.data.synthetic.driven import save_round

    path = config.path()
    if path.is_file():
        return path
    sim = sim or ClosedLoopConfig()
    routes = recovery_routes(config)
    log(f"recording {len(routes)} recovery drives on town seed {config.town_seed} into {path} ...")
    episodes = map_routes(lambda spec: record_drive(spec, config, sim), routes, config.workers)
    provenance = {
        "driver": "expert",
        "teacher": "expert",
        "disturbed_share": config.share,
        "config": asdict(config),
        "routes": [r.name for r in routes],
        "recording_version": RECORDING_VERSION,
    }
    return save_round(path, "recovery", episodes, provenance)
