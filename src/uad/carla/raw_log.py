"""A raw log of what the agent's sensors give (DESIGN.md §12): frames per camera and ego poses.

Written as an unlabeled fleet would record it, so that a raw-log data source can read it later. The
leaderboard builds a new agent per route, so each writer takes the next free numbered folder
`<folder>/000`, `001`, ... as its root:

    <root>/log.yaml                  rig name, geo-reference, the frames' conventions, camera names
    <root>/rig.yaml                  the rig (conf/rig schema): the calibration of these frames
    <root>/cameras/<CAM>/<i>.jpg     RGB, the camera's native size, i = 000000, 000001, ...
    <root>/ego.jsonl                 one line per written tick i: timestamp (s), the leaderboard frame,
                                     pose x, y (m, east / north), yaw (rad, counter-clockwise from
                                     east) of the planning-frame origin, speed (m/s), and the raw
                                     GNSS (lat, lon, alt), compass and IMU (accelerometer, gyroscope)

The simulator is synchronous, so every camera frame of line i has that line's timestamp. Nothing is
aligned or resampled here; the data source picks keyframes and builds targets from the poses.
"""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path

import numpy as np
import yaml
from PIL import Image

from uad.carla.sensing import GNSS_ID, IMU_ID, SPEED_ID, reading
from uad.data.rig import Rig

JPEG_QUALITY = 95


class RawLogWriter:
    def __init__(self, folder, rig: Rig, lat_ref: float = 0.0, lon_ref: float = 0.0):
        self.root, self.rig, self.index = new_log_folder(Path(folder)), rig, 0
        for camera in rig.names:
            (self.root / "cameras" / camera).mkdir(parents=True, exist_ok=True)
        rig_data = {
            "name": rig.name,
            "lidar": dict(zip("xyz", rig.lidar)),
            "cameras": [asdict(c) for c in rig.cameras],
        }
        for camera in rig_data["cameras"]:
            camera["native_size"] = list(camera["native_size"])
        (self.root / "rig.yaml").write_text(yaml.safe_dump(rig_data, sort_keys=False))
        log = {
            "rig": rig.name,
            "cameras": list(rig.names),
            "geo_reference": {"lat": lat_ref, "lon": lon_ref},
            "pose": "planning-frame origin (the rig's lidar): x east, y north (m), yaw counter-clockwise from east (rad)",
            "images": "cameras/<CAM>/<index>.jpg, RGB, native size",
        }
        (self.root / "log.yaml").write_text(yaml.safe_dump(log, sort_keys=False))
        self.ego = (self.root / "ego.jsonl").open("a")

    def write(self, input_data: dict, timestamp: float, pose: tuple, frame=None) -> int:
        """One tick: every camera's frame and the ego line; returns the tick's index."""
        for camera in self.rig.names:
            bgra = np.asarray(reading(input_data, camera))
            rgb = np.ascontiguousarray(bgra[..., 2::-1])  # (H, W, 3)
            Image.fromarray(rgb).save(
                self.root / "cameras" / camera / f"{self.index:06d}.jpg", quality=JPEG_QUALITY
            )
        gnss = np.asarray(reading(input_data, GNSS_ID), dtype=np.float64)
        imu = np.asarray(reading(input_data, IMU_ID), dtype=np.float64)
        line = {
            "index": self.index,
            "timestamp": float(timestamp),
            "frame": None if frame is None else int(frame),
            "x": pose[0],
            "y": pose[1],
            "yaw": pose[2],
            "speed": float(reading(input_data, SPEED_ID)["speed"]),
            "gnss": gnss[:3].tolist(),
            "compass": float(imu[6]),
            "accelerometer": imu[:3].tolist(),
            "gyroscope": imu[3:6].tolist(),
        }
        self.ego.write(json.dumps(line) + "\n")
        self.ego.flush()
        self.index += 1
        return self.index - 1

    def close(self) -> None:
        self.ego.close()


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
