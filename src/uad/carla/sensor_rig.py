"""The camera rig (conf/rig/*.yaml) as leaderboard sensors and as the model's `lidar2img`.

A rig file is data (DESIGN.md §12): per camera its mount in the ego frame (x forward, y left, z up,
metres), yaw (degrees, left positive), horizontal FOV (degrees) and native image size [H, W], plus the
LiDAR position, the origin of the planning frame (x right, y forward, z up).

CARLA places a sensor relative to the vehicle actor in a left-handed frame: x forward, y right, z up,
yaw in degrees clockwise-positive seen from above. A mount (x, y, z, yaw) is therefore (x, -y, z, -yaw).
Decision: the rig's ego-frame origin is the actor origin. The ST-P3 numbers only fit that reading
(CAM_BACK at x = -1.6 lies inside the car from the actor centre but 0.5 m behind the bumper from the
rear axle), and the leaderboard refuses any sensor further than 3 m from the actor origin.

The camera renders at its native size (square pixels, principal point at the centre); the agent
resizes it to the model's size, and the intrinsics follow the resize (fx and fy scale separately,
corner-aligned, as the nuScenes source scales its intrinsics).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from uad import CONFIG_DIR


@dataclass(frozen=True)
class Camera:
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
    lidar: tuple[float, float, float]  # ego frame (x forward, y left, z up): the planning-frame origin
    cameras: tuple[Camera, ...]

    @classmethod
    def load(cls, rig: str) -> Rig:
        """A rig by name (conf/rig/<name>.yaml) or by path to a YAML file."""
        path = Path(rig) if str(rig).endswith((".yaml", ".yml")) else Path(CONFIG_DIR) / "rig" / f"{rig}.yaml"
        if not path.is_file():
            known = sorted(p.stem for p in (Path(CONFIG_DIR) / "rig").glob("*.yaml"))
            raise FileNotFoundError(f"rig {rig!r}: no file {path} (named rigs: {known})")
        data = yaml.safe_load(path.read_text()) or {}
        try:
            lidar = tuple(float(data["lidar"][k]) for k in "xyz")
            cameras = tuple(
                Camera(
                    str(c["name"]),
                    float(c["x"]),
                    float(c["y"]),
                    float(c["z"]),
                    float(c["yaw_deg"]),
                    float(c["fov_deg"]),
                    (int(c["native_size"][0]), int(c["native_size"][1])),
                )
                for c in data["cameras"]
            )
        except (KeyError, TypeError, IndexError) as err:
            raise ValueError(f"rig file {path}: missing or malformed field {err}") from err
        names = [c.name for c in cameras]
        if not cameras or len(set(names)) != len(names):
            raise ValueError(f"rig file {path}: needs at least one camera and unique names, got {names}")
        if not all(math.isfinite(v) for v in lidar):
            raise ValueError(f"rig file {path}: lidar position {lidar} is not finite")
        for c in cameras:
            finite = all(math.isfinite(v) for v in (c.x, c.y, c.z, c.yaw_deg))
            if not finite or not 0 < c.fov_deg < 180 or min(c.native_size) <= 0:
                raise ValueError(
                    f"rig file {path}: camera {c.name} has mount {(c.x, c.y, c.z, c.yaw_deg)}, fov "
                    f"{c.fov_deg}, size {c.native_size} (finite, 0 < fov < 180, positive size)"
                )
        return cls(str(data.get("name", path.stem)), lidar, cameras)

    @property
    def names(self) -> list[str]:
        return [c.name for c in self.cameras]

    def camera_sensors(self) -> list[dict]:
        """Leaderboard sensor specs of the cameras (CARLA frame, degrees, native size)."""
        return [
            {
                "type": "sensor.camera.rgb",
                "id": c.name,
                **carla_mount(c.x, c.y, c.z, c.yaw_deg),
                "width": c.native_size[1],
                "height": c.native_size[0],
                "fov": c.fov_deg,
            }
            for c in self.cameras
        ]

    def lidar_mount(self) -> dict:
        """Leaderboard x, y, z, roll, pitch, yaw of a sensor at the planning-frame origin (GNSS, IMU)."""
        return carla_mount(*self.lidar, 0.0)

    def lidar2img(self, image_size: tuple[int, int]) -> np.ndarray:
        """[N, 4, 4] planning frame -> homogeneous pixels of images resized to image_size (H, W)."""
        h, w = image_size
        lx, ly, lz = self.lidar
        out = np.zeros((len(self.cameras), 4, 4))
        for n, c in enumerate(self.cameras):
            a = math.radians(c.yaw_deg)
            # camera axes (OpenCV: x right, y down, z optical) in the planning frame, as rows
            rot = np.array(
                [[math.cos(a), math.sin(a), 0.0], [0.0, 0.0, -1.0], [-math.sin(a), math.cos(a), 0.0]]
            )
            position = np.array([-(c.y - ly), c.x - lx, c.z - lz])  # planning frame: x right, y forward
            focal = (c.native_size[1] / 2) / math.tan(math.radians(c.fov_deg) / 2)  # native pixels
            k = np.eye(4)
            k[0, 0], k[1, 1] = focal * w / c.native_size[1], focal * h / c.native_size[0]
            k[0, 2], k[1, 2] = w / 2, h / 2
            extrinsic = np.eye(4)
            extrinsic[:3, :3], extrinsic[:3, 3] = rot, -rot @ position
            out[n] = k @ extrinsic
        return out


def carla_mount(x: float, y: float, z: float, yaw_deg: float) -> dict:
    """Ego-frame mount (x forward, y left, z up, yaw left positive) -> CARLA's (y right, yaw right)."""
    return {"x": x, "y": 0.0 - y, "z": z, "roll": 0.0, "pitch": 0.0, "yaw": 0.0 - yaw_deg}  # 0.0 - v: no -0.0
