"""A camera rig as data (DESIGN.md §12): camera names, mounts and fields of view, read from conf/rig/.

The rig files (`conf/rig/nuscenes.yaml`, `conf/rig/stp3.yaml`, or a user's own) give, per camera, the
mount in the ego frame (x forward, y left, z up, metres), the yaw (degrees, left positive, cameras
level), the horizontal field of view and the native image size [H, W], plus the LiDAR mount: the
origin of the planning frame. The ego frame's origin is the vehicle's reference point: for nuScenes
the rear axle on the ground (the ego frame of its calibration); for CARLA the vehicle actor's origin
(the ST-P3 numbers of `stp3.yaml` assume that: CAM_BACK at x = -1.6 m).

This is the one reader of the rig files: the synthetic town, nuScenes, raw logs, the closed loop and
the CARLA agent (`uad.carla.sensor_rig` turns a `Rig` into leaderboard sensors and `lidar2img`) all
load a `Rig` here. Every mount and the LiDAR position must be finite, 0 < fov < 180 and the native
size positive integers; an error names the file (or "rig mapping") and the camera.
"""

from __future__ import annotations

import math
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
    x: float  # ego frame: forward (m)
    y: float  # left (m)
    z: float  # up (m)
    yaw_deg: float  # counter-clockwise (left) positive, 0 = forward
    fov_deg: float  # horizontal
    native_size: tuple[int, int]  # (H, W) the sensor renders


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
    is_path = "/" in text or text.endswith((".yaml", ".yml"))
    path = Path(text) if is_path else RIG_DIR / f"{text}.yaml"
    if not path.is_file():
        raise FileNotFoundError(
            f"rig: no rig file {path} (named rigs: {rig_names()}; or give the path to a rig YAML)"
        )
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict):
        raise ValueError(f"rig {path}: expected a mapping with 'name', 'lidar' and 'cameras'")
    return _parse(data, str(path))


def _number(value, what: str) -> float:
    """A finite float, or a ValueError naming `what` (the file and the camera or the LiDAR)."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = math.nan
    if isinstance(value, bool) or not math.isfinite(number):
        raise ValueError(f"{what} must be a finite number, got {value!r}")
    return number


def _camera(cam, i: int, where: str) -> CameraMount:
    if not isinstance(cam, Mapping):
        raise ValueError(f"rig {where}: cameras[{i}] must be a mapping of {list(CAMERA_FIELDS)}, got {cam!r}")
    label = f"camera {cam['name']} (cameras[{i}])" if "name" in cam else f"cameras[{i}]"
    missing = [f for f in CAMERA_FIELDS if f not in cam]
    if missing:
        raise KeyError(f"rig {where}: {label} has no field(s) {missing}")
    x, y, z, yaw, fov = (
        _number(cam[f], f"rig {where}: {label} {f}") for f in ("x", "y", "z", "yaw_deg", "fov_deg")
    )
    if not 0.0 < fov < 180.0:
        raise ValueError(f"rig {where}: {label} fov_deg must be in (0, 180), got {cam['fov_deg']}")
    size = cam["native_size"]
    try:
        hw = [_number(v, "native_size") for v in size] if isinstance(size, (list, tuple)) else []
    except ValueError:
        hw = []
    if len(hw) != 2 or not all(v > 0 and v.is_integer() for v in hw):
        raise ValueError(f"rig {where}: {label} native_size must be [H, W], two integers > 0, got {size!r}")
    return CameraMount(str(cam["name"]), x, y, z, yaw, fov, native_size=(int(hw[0]), int(hw[1])))


def _parse(data: dict, where: str) -> Rig:
    for key in ("lidar", "cameras"):
        if key not in data:
            raise KeyError(f"rig {where}: missing field {key!r}")
    cameras = data["cameras"]
    if not isinstance(cameras, list) or not cameras:
        raise ValueError(f"rig {where}: 'cameras' must be a non-empty list, got {cameras!r}")
    mounts = [_camera(cam, i, where) for i, cam in enumerate(cameras)]
    names = [m.name for m in mounts]
    if len(set(names)) != len(names):
        raise ValueError(f"rig {where}: camera names must be unique, got {names}")
    lidar = data["lidar"]
    if not isinstance(lidar, Mapping):
        raise ValueError(f"rig {where}: lidar must be a mapping of x, y, z, got {lidar!r}")
    missing = [f for f in ("x", "y", "z") if f not in lidar]
    if missing:
        raise KeyError(f"rig {where}: lidar has no field(s) {missing}")
    position = tuple(_number(lidar[f], f"rig {where}: lidar {f}") for f in ("x", "y", "z"))
    return Rig(str(data.get("name", where)), tuple(mounts), position)
