"""A camera rig as data (DESIGN.md §12): camera names, mounts and fields of view, read from conf/rig/.

The rig files (`conf/rig/nuscenes.yaml`, `conf/rig/stp3.yaml`, or a user's own) give, per camera, the
mount in the ego frame (rear axle on the ground: x forward, y left, z up, metres), the yaw (degrees,
left positive, cameras level), the horizontal field of view and the native image size [H, W], plus
the LiDAR mount: the origin of the planning frame. The same files are read by the CARLA agent, so this
module only reads them; a source that renders (the town) turns a `Rig` into projections.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import yaml
from omegaconf import OmegaConf

from uad import CONFIG_DIR

RIG_DIR = Path(CONFIG_DIR) / "rig"
CAMERA_FIELDS = ("name", "x", "y", "z", "yaw_deg", "fov_deg", "native_size")


@dataclass(frozen=True)
class CameraMount:
    name: str
    x: float
    y: float
    z: float
    yaw_deg: float
    fov_deg: float
    native_size: tuple[int, int]  # (H, W)


@dataclass(frozen=True)
class Rig:
    name: str
    cameras: tuple[CameraMount, ...]
    lidar: tuple[float, float, float]  # planning-frame origin in the ego frame (x forward, y left, z up)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.cameras)


def rig_names() -> list[str]:
    """The named rigs of conf/rig/."""
    return sorted(p.stem for p in RIG_DIR.glob("*.yaml"))


def load_rig(spec) -> Rig:
    """A `Rig` from a rig name of conf/rig/ ("nuscenes", "stp3"), a path to a rig YAML, or its mapping."""
    if isinstance(spec, Rig):
        return spec
    if OmegaConf.is_config(spec):  # a rig mapping inside a Hydra config
        spec = OmegaConf.to_container(spec, resolve=True)
    if isinstance(spec, Mapping):
        return _parse(dict(spec), "rig mapping")
    text = str(spec)
    path = RIG_DIR / f"{text}.yaml" if "/" not in text and not text.endswith(".yaml") else Path(text)
    if not path.is_file():
        raise FileNotFoundError(
            f"rig: no rig file {path} (named rigs: {rig_names()}; or give the path to a rig YAML)"
        )
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict):
        raise ValueError(f"rig {path}: expected a mapping with 'name', 'lidar' and 'cameras'")
    return _parse(data, str(path))


def _parse(data: dict, where: str) -> Rig:
    for key in ("lidar", "cameras"):
        if key not in data:
            raise KeyError(f"rig {where}: missing field {key!r}")
    cameras = data["cameras"]
    if not isinstance(cameras, list) or not cameras:
        raise ValueError(f"rig {where}: 'cameras' must be a non-empty list, got {cameras!r}")
    mounts = []
    for i, cam in enumerate(cameras):
        missing = [f for f in CAMERA_FIELDS if f not in cam]
        if missing:
            raise KeyError(f"rig {where}: cameras[{i}] has no field(s) {missing}")
        size = tuple(int(v) for v in cam["native_size"])
        if len(size) != 2 or min(size) <= 0:
            raise ValueError(f"rig {where}: cameras[{i}].native_size must be [H, W] > 0, got {size}")
        if not 0.0 < float(cam["fov_deg"]) < 180.0:
            raise ValueError(f"rig {where}: cameras[{i}].fov_deg must be in (0, 180), got {cam['fov_deg']}")
        mounts.append(
            CameraMount(
                str(cam["name"]),
                *(float(cam[f]) for f in ("x", "y", "z", "yaw_deg", "fov_deg")),
                native_size=size,
            )
        )
    names = [m.name for m in mounts]
    if len(set(names)) != len(names):
        raise ValueError(f"rig {where}: camera names must be unique, got {names}")
    lidar = data["lidar"]
    missing = [f for f in ("x", "y", "z") if f not in lidar]
    if missing:
        raise KeyError(f"rig {where}: lidar has no field(s) {missing}")
    return Rig(str(data.get("name", where)), tuple(mounts), tuple(float(lidar[f]) for f in ("x", "y", "z")))
