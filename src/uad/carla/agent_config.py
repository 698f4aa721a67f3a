"""What `--agent-config` names: a checkpoint, a run directory, or a YAML file of `CarlaAgentConfig`.

A checkpoint or run directory alone drives with the defaults below (the ST-P3 rig, CARLA's Lincoln
MKZ geometry, the town's controller gains). A YAML file (example: conf/carla_agent.yaml) sets
`ckpt_path` and any field to change; its relative paths (ckpt_path, a rig file, raw_log) are relative
to the YAML's folder; an unknown key is an error that names it.

Vehicle defaults, for the leaderboard 1.0 ego car (vehicle.lincoln.mkz2017): wheelbase 2.85 m; front
wheels turn 70 degrees at steer = 1 (CARLA's physics control for that car; `max_steer` maps the
controller's wheel angle to CARLA's steer, check it with `vehicle.get_physics_control()` on another
car); the rear axle about half a wheelbase behind the actor origin, so the planning-frame origin
(the rig's LiDAR, 1.3 m ahead of the actor origin) is 1.3 + 1.425 m ahead of the rear axle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from pathlib import Path

import yaml

from uad.checkpoint import resolve_ckpt_path
from uad.closed_loop.controller import ControllerConfig
from uad.closed_loop.vehicle import VehicleConfig


def mkz_vehicle() -> VehicleConfig:
    return VehicleConfig(wheelbase=2.85, max_steer=math.radians(70.0), rear_axle_offset=1.3 + 1.425)


@dataclass
class CarlaAgentConfig:
    ckpt_path: str = ""  # checkpoint file or run directory (its checkpoints/last.ckpt)
    rig: str = "stp3"  # conf/rig/<name>.yaml or a path to a rig YAML
    queue_length: int = 2  # frames per batch when the run directory has no config_resolved.yaml
    plan_interval: float = 0.5  # s between plans (UAD plans at 2 Hz; the last plan is held between)
    lat_ref: float = 0.0  # the map's geo-reference (deg): 0, 0 for the leaderboard towns
    lon_ref: float = 0.0
    gnss_gain: float = (
        0.05  # share of each GNSS fix's innovation taken (uad.carla.gnss.PositionFilter); 1 = raw
    )
    device: str = "auto"  # torch device of the model: auto = cuda when available, else cpu
    raw_log: str | None = None  # a folder: also record a raw log there, NNN/ per route (uad.carla.raw_log)
    raw_log_interval: float = 0.1  # s between recorded camera frames (10 Hz); poses and CAN every tick
    vehicle: VehicleConfig = field(default_factory=mkz_vehicle)
    controller: ControllerConfig = field(default_factory=ControllerConfig)

    def __post_init__(self):
        for name in ("plan_interval", "raw_log_interval"):
            if not getattr(self, name) > 0:
                raise ValueError(f"CARLA agent config: {name} must be > 0 s, got {getattr(self, name)}")
        if not 0 < self.gnss_gain <= 1:
            raise ValueError(f"CARLA agent config: gnss_gain must be in (0, 1], got {self.gnss_gain}")


def load_agent_config(path: str) -> CarlaAgentConfig:
    """The config `--agent-config` names; raises naming the file, the key or the missing checkpoint."""
    path = str(path or "")
    if not path:
        raise ValueError(
            "CARLA agent: --agent-config is empty; pass a checkpoint, a run directory or an agent YAML"
        )
    if not path.endswith((".yaml", ".yml")):
        return CarlaAgentConfig(ckpt_path=checked_ckpt(path, "--agent-config"))
    if not Path(path).is_file():
        raise FileNotFoundError(f"CARLA agent config {path}: no such file")
    values = yaml.safe_load(Path(path).read_text()) or {}
    nested = {"vehicle": mkz_vehicle(), "controller": ControllerConfig()}
    known = {f.name for f in fields(CarlaAgentConfig)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ValueError(f"CARLA agent config {path}: unknown key(s) {unknown}; known: {sorted(known)}")
    for key, default in nested.items():
        sub = dict(values.get(key) or {})
        names = {f.name for f in fields(default)}
        bad = sorted(set(sub) - names)
        if bad:
            raise ValueError(f"CARLA agent config {path}: unknown key(s) {key}.{bad}; known: {sorted(names)}")
        values[key] = type(default)(**{**{n: getattr(default, n) for n in names}, **sub})
    ckpt = str(values.get("ckpt_path") or "")
    if ckpt in ("", "???"):
        raise ValueError(f"CARLA agent config {path}: ckpt_path is required (a checkpoint or run directory)")
    values["ckpt_path"] = checked_ckpt(beside(ckpt, path), path)
    if str(values.get("rig", "")).endswith((".yaml", ".yml")):
        values["rig"] = beside(values["rig"], path)
    if values.get("raw_log"):
        values["raw_log"] = beside(values["raw_log"], path)
    return CarlaAgentConfig(**values)


def beside(value: str, config_path: str) -> str:
    """A path of the YAML file, relative to the YAML's folder unless absolute."""
    return str(value) if Path(value).is_absolute() else str(Path(config_path).parent / value)


def checked_ckpt(ckpt_path: str, where: str) -> str:
    """The checkpoint file of a file or run directory, or an error naming both paths."""
    try:
        return resolve_ckpt_path(ckpt_path, "logs", "train", "**")
    except FileNotFoundError as err:
        raise FileNotFoundError(f"CARLA agent ({where}): {err}") from err
