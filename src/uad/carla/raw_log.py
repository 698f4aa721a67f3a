"""What the agent's sensors give, recorded as a raw log (docs/raw_logs.md) that `data=raw_log` reads.

The leaderboard builds a new agent per route (the autopilot collection a recorder per episode), so
each recorder takes the next free numbered folder `<folder>/000`, `001`, ... as its log: `<folder>`
is a `data.dataset.root` of logs. Written through `uad.data.raw_log.writer`, as the town and
nuScenes exporters write theirs:

- `calibration.json` (at the start): the rig's cameras (intrinsics at the native size, camera -> ego
  from the same mount as `sensor_rig.lidar2img`) and the planning frame (the rig's LiDAR).
- `ego_poses.csv`, every tick: the ego frame (the vehicle actor's origin, x forward, y left, z up) in
  a metric world frame (x east, y north from the map's geo-reference, z up). The agent (`write`)
  gives its GNSS / compass estimate of the planning-frame origin (`SensorBatcher.pose`; planar,
  z = 0); the autopilot collection (`write_ego`, `uad.carla.collect`) the simulator's transform.
- `can.csv`, every tick: velocity (speedometer, forward), acceleration (IMU accelerometer, gravity
  included as CARLA reports it) and angular velocity (IMU gyroscope) in the ego frame; the IMU is
  CARLA's left-handed frame (x forward, y right, z up): y of the acceleration and x, z of the
  angular velocity change sign.
- `cameras/<CAM>/<timestamp_us>.jpg`, every `interval` s: RGB at the native size.

Timestamps are the simulation time in microseconds (synchronous: every sensor of a tick has the tick's
time). Poses and CAN rows are buffered and both tables rewritten every `FLUSH_S` of simulation time
and on `close`, each through a temporary file and a rename, so a crash loses at most the last
`FLUSH_S` of poses and leaves no half-written table (frames after the last pose are outside the pose
span and ignored by the reader). A route shorter than two ticks leaves no log.
"""

from __future__ import annotations

import math
import os
import shutil
from pathlib import Path

import numpy as np
from PIL import Image

from uad.carla.sensing import IMU_ID, SPEED_ID, reading
from uad.carla.sensor_rig import camera_from_planning, native_intrinsic
from uad.data.poses import matrix_quaternion, pose_matrices, yaw_quaternion
from uad.data.raw_log import writer
from uad.data.raw_log.reader import CAMERAS, CAN, POSES
from uad.data.rig import Rig

JPEG_QUALITY = 95
FLUSH_S = 10.0  # s of simulation time between rewrites of ego_poses.csv and can.csv
PENDING = ".pending"  # folder of the log where a table is written before it is renamed into place
PLAN_QUATERNION = yaw_quaternion(-math.pi / 2)  # planning frame (x right, y forward) -> ego frame


def calibration(rig: Rig) -> list[dict]:
    """calibration.json camera records of the rig: camera -> ego = planning -> ego @ camera -> planning."""
    plan2ego = pose_matrices(np.asarray(rig.lidar, dtype=np.float64), PLAN_QUATERNION)[0]
    records = []
    for camera in rig.cameras:
        cam2ego = plan2ego @ np.linalg.inv(camera_from_planning(camera, rig.lidar))
        size_wh = camera.native_size[::-1]
        records.append(
            writer.camera_record(
                camera.name,
                size_wh,
                native_intrinsic(camera),
                cam2ego[:3, 3],
                matrix_quaternion(cam2ego[:3, :3]),
            )
        )
    return records


class RawLogRecorder:
    def __init__(self, folder, rig: Rig, interval: float = 0.1):
        self.root, self.rig, self.interval = new_log_folder(Path(folder)), rig, float(interval)
        writer.write_calibration(self.root, calibration(rig), rig.lidar, PLAN_QUATERNION)
        self.stamps: list[int] = []
        self.poses: list[list[float]] = []  # x, y, z, qw, qx, qy, qz
        self.can: list[list[float]] = []  # vx, vy, vz, ax, ay, az, wx, wy, wz
        self.frame_time: float | None = None
        self.flush_time: float | None = None

    def write(self, input_data: dict, timestamp: float, pose: tuple) -> None:
        """One tick of the agent: `pose` is its (x east, y north, yaw) of the planning-frame origin
        (the rig's LiDAR), planar (z = 0)."""
        x, y, yaw = pose
        lx, ly, _ = self.rig.lidar
        cos, sin = math.cos(yaw), math.sin(yaw)
        ego = (x - lx * cos + ly * sin, y - lx * sin - ly * cos)  # the LiDAR is (lx, ly) in the ego frame
        self.write_ego(input_data, timestamp, (*ego, 0.0), yaw_quaternion(yaw))

    def write_ego(self, input_data: dict, timestamp: float, translation, quaternion) -> None:
        """One tick: the ego pose (ego frame -> world: translation [3], quaternion w, x, y, z) and the
        CAN row, and every `interval` the cameras' frames."""
        stamp = int(round(float(timestamp) * 1e6))
        if self.stamps and stamp <= self.stamps[-1]:
            return  # a repeated tick: the tables need strictly increasing timestamps
        self.stamps.append(stamp)
        self.poses.append([*(float(v) for v in translation), *(float(v) for v in quaternion)])
        imu = np.asarray(reading(input_data, IMU_ID), dtype=np.float64)
        speed = float(reading(input_data, SPEED_ID)["speed"])
        self.can.append([speed, 0.0, 0.0, imu[0], -imu[1], imu[2], -imu[3], imu[4], -imu[5]])
        if self.frame_time is None or timestamp - self.frame_time >= self.interval - 1e-6:
            for camera in self.rig.names:
                bgra = np.asarray(reading(input_data, camera))
                rgb = np.ascontiguousarray(bgra[..., 2::-1])  # (H, W, 3)
                Image.fromarray(rgb).save(
                    writer.frame_path(self.root, camera, stamp, ".jpg"), quality=JPEG_QUALITY
                )
            self.frame_time = timestamp
        if self.flush_time is None:
            self.flush_time = timestamp
        elif timestamp - self.flush_time >= FLUSH_S - 1e-6:
            self.flush()
            self.flush_time = timestamp

    def flush(self) -> None:
        """Rewrite ego_poses.csv and can.csv with every tick so far (atomically, by rename)."""
        if len(self.stamps) < 2:
            return  # the reader needs two poses
        pending = self.root / PENDING
        pending.mkdir(exist_ok=True)
        values = np.asarray(self.poses)
        writer.write_poses(pending, self.stamps, values[:, :3], values[:, 3:])
        can = np.asarray(self.can)
        writer.write_can(pending, self.stamps, can[:, :3], can[:, 3:6], can[:, 6:])
        for name in (POSES, CAN):
            os.replace(pending / name, self.root / name)

    def close(self) -> None:
        if len(self.stamps) < 2 or not (self.root / CAMERAS).is_dir():
            shutil.rmtree(self.root)  # too short to be a log the reader accepts
            return
        self.flush()
        shutil.rmtree(self.root / PENDING, ignore_errors=True)


def new_log_folder(folder: Path) -> Path:
    """The first free `folder/NNN`, created (mkdir fails if another writer took it first)."""
    folder.mkdir(parents=True, exist_ok=True)
    for i in range(1000):
        try:
            (folder / f"{i:03d}").mkdir()
            return folder / f"{i:03d}"
        except FileExistsError:
            continue
    raise FileExistsError(f"raw log {folder}: 000 ... 999 are all taken; pick a new folder")
