"""The leaderboard's sensor dict -> the model batch of DESIGN.md §3 (only `MODEL_INPUT_KEYS`).

`input_data[sensor_id] = (frame, data)`: a camera is a BGRA uint8 array [H, W, 4] at the rig's native
size, the speedometer `{'speed': m/s}`, the IMU a 7-array (accelerometer xyz, gyroscope xyz, compass),
the GNSS (lat, lon, alt). Cameras are converted to RGB, resized to the model's size with PIL bilinear
(as the nuScenes source resizes its files) and normalised; GNSS (filtered with the speedometer) and
compass give the pose of the planning-frame origin (the GNSS is mounted there) in the agent's world
frame (`uad.carla.gnss`).

The queue is the observation queue of the town: one frame per planning tick (0.5 s apart, oldest
first), the oldest repeated at the start of a route; `ego_motion` maps each queued frame into the
current one, `lidar2img` is the rig's, the same for every frame.
"""

from __future__ import annotations

from collections import deque

import numpy as np
import torch
from PIL import Image

from uad.carla.gnss import PositionFilter, compass_to_yaw, gps_to_xy
from uad.carla.sensor_rig import GNSS_ID, IMU_ID, SPEED_ID, lidar2img
from uad.closed_loop.observation import relative_motion
from uad.data.batch import normalize_images
from uad.data.rig import Rig


def reading(input_data: dict, sensor_id: str):
    """The data of one sensor; a clear error naming the id when the dict lacks it."""
    if sensor_id not in input_data:
        raise KeyError(
            f"CARLA agent: the sensor dict has no sensor {sensor_id!r} (got {sorted(input_data)}); "
            "does sensors() match the rig the agent was set up with?"
        )
    return input_data[sensor_id][1]


class SensorBatcher:
    def __init__(
        self,
        rig: Rig,
        image_size,
        queue_length: int,
        lat_ref: float = 0.0,
        lon_ref: float = 0.0,
        position=None,
    ):
        self.rig, self.image_size = rig, (int(image_size[0]), int(image_size[1]))
        self.queue_length, self.lat_ref, self.lon_ref = int(queue_length), float(lat_ref), float(lon_ref)
        self.position = position or PositionFilter(gain=1.0)  # raw GNSS unless given a filter
        self.lidar2img = torch.from_numpy(lidar2img(rig, self.image_size)).float()  # (N, 4, 4)
        self.frames: deque = deque(maxlen=self.queue_length)  # (pose, images [N, 3, H, W])
        self.yaw = 0.0  # last valid compass heading (CARLA's compass can read NaN on the first ticks)

    def pose(self, input_data: dict, timestamp: float) -> tuple[float, float, float]:
        """World (x east, y north, yaw) of the planning-frame origin: the compass, and the GNSS fix
        through the position filter (with the speedometer)."""
        lat, lon = np.asarray(reading(input_data, GNSS_ID), dtype=np.float64)[:2]
        compass = float(np.asarray(reading(input_data, IMU_ID), dtype=np.float64)[6])
        if np.isfinite(compass):
            self.yaw = compass_to_yaw(compass)
        fix = gps_to_xy(lat, lon, self.lat_ref, self.lon_ref)
        x, y = self.position.update(fix, self.yaw, max(self.speed(input_data), 0.0), timestamp)
        return float(x), float(y), self.yaw

    def speed(self, input_data: dict) -> float:
        return float(reading(input_data, SPEED_ID)["speed"])

    def images(self, input_data: dict) -> torch.Tensor:
        """Normalised float [N, 3, H, W] of the rig's cameras, in rig order."""
        height, width = self.image_size
        out = torch.empty(len(self.rig.cameras), 3, height, width)
        for n, camera in enumerate(self.rig.cameras):
            bgra = np.asarray(reading(input_data, camera.name))
            want = (*camera.native_size, 4)
            if bgra.shape != want or bgra.dtype != np.uint8:
                raise ValueError(
                    f"CARLA agent: camera {camera.name!r} gave {bgra.dtype} {bgra.shape}, expected uint8 {want} (BGRA)"
                )
            rgb = Image.fromarray(np.ascontiguousarray(bgra[..., 2::-1])).resize(
                (width, height), Image.BILINEAR
            )
            out[n] = torch.from_numpy(np.asarray(rgb).copy()).permute(2, 0, 1).float() / 255.0  # (3, H, W)
        return normalize_images(out)

    def record(self, input_data: dict, pose: tuple) -> None:
        """Push the current frame (cameras at this pose) onto the queue."""
        self.frames.append((tuple(pose), self.images(input_data)))

    def batch(self, ego_status: np.ndarray, command: int) -> dict:
        """The model batch [B = 1] of the queue (the current frame is the last one recorded)."""
        frames = list(self.frames)
        frames = [frames[0]] * (self.queue_length - len(frames)) + frames  # repeat the oldest at a start
        ref = frames[-1][0]
        motion = np.stack([relative_motion(p, ref) for p, _ in frames])  # (Q, 4, 4)
        return {
            "images": torch.stack([im for _, im in frames])[None],  # (1, Q, N, 3, H, W)
            "lidar2img": self.lidar2img[None, None].repeat(1, self.queue_length, 1, 1, 1),  # (1, Q, N, 4, 4)
            "ego_motion": torch.from_numpy(motion).float()[None],  # (1, Q, 4, 4)
            "ego_status": torch.as_tensor(np.asarray(ego_status), dtype=torch.float32)[None],  # (1, 6)
            "command": torch.tensor([int(command)], dtype=torch.long),  # (1,)
        }
