"""A camera rig (`uad.data.rig.Rig`, read by `uad.data.rig.load_rig`) as leaderboard sensors and as the
model's `lidar2img`.

The rig file is data (DESIGN.md §12), read and checked by `uad.data.rig` alone: per camera its mount
in the ego frame (x forward, y left, z up, metres), yaw (degrees, left positive), horizontal FOV
(degrees) and native image size [H, W], plus the LiDAR position, the origin of the planning frame
(x right, y forward, z up). The ego frame's origin is the vehicle's reference point; in CARLA that is
the vehicle actor's origin. The ST-P3 numbers (conf/rig/stp3.yaml) assume that reading (CAM_BACK at
x = -1.6 lies inside the car from the actor centre but 0.5 m behind the bumper from the rear axle),
and the leaderboard refuses any sensor further than 3 m from the actor origin.

CARLA places a sensor relative to the vehicle actor in a left-handed frame: x forward, y right, z up,
yaw in degrees clockwise-positive seen from above. A mount (x, y, z, yaw) is therefore (x, -y, z, -yaw).

The camera renders at its native size (square pixels, principal point at the centre); the agent
resizes it to the model's size, and the intrinsics follow the resize (fx and fy scale separately,
corner-aligned, as the nuScenes source scales its intrinsics).
"""

from __future__ import annotations

import math

import numpy as np

from uad.data.rig import Rig

GNSS_ID, IMU_ID, SPEED_ID = "GPS", "IMU", "SPEED"


def rig_sensors(rig: Rig) -> list[dict]:
    """Leaderboard sensor specs: the rig's cameras, GNSS + IMU at the planning-frame origin, the
    speedometer. The agent's `sensors()` and the autopilot collection (`uad.carla.collect`) mount these."""
    mount = lidar_mount(rig)
    return [
        *camera_sensors(rig),
        {"type": "sensor.other.imu", "id": IMU_ID, **mount, "sensor_tick": 0.05},
        {"type": "sensor.other.gnss", "id": GNSS_ID, **mount, "sensor_tick": 0.01},
        {"type": "sensor.speedometer", "id": SPEED_ID, "reading_frequency": 20},
    ]


def camera_sensors(rig: Rig) -> list[dict]:
    """Leaderboard sensor specs of the rig's cameras (CARLA frame, degrees, native size)."""
    return [
        {
            "type": "sensor.camera.rgb",
            "id": c.name,
            **carla_mount(c.x, c.y, c.z, c.yaw_deg),
            "width": c.native_size[1],
            "height": c.native_size[0],
            "fov": c.fov_deg,
        }
        for c in rig.cameras
    ]


def lidar_mount(rig: Rig) -> dict:
    """Leaderboard x, y, z, roll, pitch, yaw of a sensor at the planning-frame origin (GNSS, IMU)."""
    return carla_mount(*rig.lidar, 0.0)


def lidar2img(rig: Rig, image_size: tuple[int, int]) -> np.ndarray:
    """[N, 4, 4] planning frame -> homogeneous pixels of the rig's images resized to image_size (H, W)."""
    h, w = image_size
    out = np.zeros((len(rig.cameras), 4, 4))
    for n, c in enumerate(rig.cameras):
        k = np.eye(4)
        k[:3, :3] = native_intrinsic(c)
        k[0] *= w / c.native_size[1]  # corner-aligned: the principal point stays at the centre
        k[1] *= h / c.native_size[0]
        out[n] = k @ camera_from_planning(c, rig.lidar)
    return out


def native_intrinsic(camera) -> np.ndarray:
    """[3, 3] pinhole of the camera at its native size: square pixels, principal point at the centre."""
    height, width = camera.native_size
    focal = (width / 2) / math.tan(math.radians(camera.fov_deg) / 2)
    return np.array([[focal, 0.0, width / 2], [0.0, focal, height / 2], [0.0, 0.0, 1.0]])


def camera_from_planning(camera, lidar) -> np.ndarray:
    """[4, 4] planning frame (x right, y forward, z up, at the LiDAR) -> camera axes (OpenCV: x right,
    y down, z optical) of a level camera."""
    a = math.radians(camera.yaw_deg)
    # camera axes in the planning frame, as rows
    rot = np.array([[math.cos(a), math.sin(a), 0.0], [0.0, 0.0, -1.0], [-math.sin(a), math.cos(a), 0.0]])
    lx, ly, lz = lidar
    # the camera's position in the planning frame (x right, y forward)
    position = np.array([-(camera.y - ly), camera.x - lx, camera.z - lz])
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = rot, -rot @ position
    return out


def carla_mount(x: float, y: float, z: float, yaw_deg: float) -> dict:
    """Ego-frame mount (x forward, y left, z up, yaw left positive) -> CARLA's (y right, yaw right)."""
    return {"x": x, "y": 0.0 - y, "z": z, "roll": 0.0, "pitch": 0.0, "yaw": 0.0 - yaw_deg}  # 0.0 - v: no -0.0
