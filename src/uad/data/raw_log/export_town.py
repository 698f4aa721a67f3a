"""The synthetic town as raw logs: what an unlabeled fleet would have recorded driving it.

One log per scene: PNG frames of the rig's cameras at the keyframes, the calibration of that rig,
the ego poses at the simulation's 10 Hz and a can.csv of the expert's velocity, acceleration and yaw
rate, and nothing else (no boxes, no map). The ego frame is the rig's (x forward, y left, z up; its
origin on the ground at the vehicle's reference point the mounts are given from: nuScenes' rear
axle, CARLA's actor origin for `stp3`): the town's ego point is the rig's LiDAR, `lidar.x, lidar.y`
ahead of that origin and `lidar.z` above. Timestamps are the simulation step times (step x 0.1 s, in microseconds).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import torch
from PIL import Image

from uad.data.poses import matrix_quaternion, yaw_quaternion
from uad.data.raw_log import writer
from uad.data.synthetic import SyntheticTownDataset
from uad.data.synthetic.simulation import DT

STEP_US = int(round(DT * 1e6))
# camera axes (x right, y down, z forward) -> ego axes (x forward, y left, z up) of a level camera
CAM_BASE = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])
PLAN_QUAT = yaw_quaternion(-math.pi / 2)  # planning frame (x right, y forward) -> ego frame


def _rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def export_town(
    out: str | Path,
    split: str = "val",
    scenes=(0,),
    keyframes: int | None = None,
    image_size=(128, 224),
    rig="nuscenes",
    seeds=None,
) -> list[Path]:
    """Write one log per scene index of `split` under `out`; returns the log folders."""
    num = max(scenes) + 1
    ds = SyntheticTownDataset(
        split, None, image_size=image_size, queue_length=1, num_scenes={split: num},
        seeds=seeds, rig=rig,
    )  # fmt: skip
    rig_data, cam_rig = ds.rig.rig, ds.rig
    lx, ly, lz = rig_data.lidar
    cameras = [
        writer.camera_record(
            m.name,
            image_size[::-1],
            k,
            (m.x, m.y, m.z),
            matrix_quaternion(_rot_z(math.radians(m.yaw_deg)) @ CAM_BASE),
        )
        for m, k in zip(rig_data.cameras, cam_rig.intrinsics())
    ]
    folders = []
    for index in scenes:
        scene = ds.scene(index)
        folder = Path(out) / scene.name
        writer.write_calibration(folder, cameras, (lx, ly, lz), PLAN_QUAT)
        steps = np.arange(scene.keyframe_steps[-1] + 1)  # the scene (and its trajectories) ends there
        yaw = scene.ego_yaw[steps]
        heading = np.stack([np.cos(yaw), np.sin(yaw)], -1)
        left = np.stack([-np.sin(yaw), np.cos(yaw)], -1)
        ego_xy = scene.ego_xy[steps] - lx * heading - ly * left  # rear axle below and behind the LiDAR
        xyz = np.concatenate([ego_xy, np.zeros((len(steps), 1))], 1)
        writer.write_poses(folder, steps * STEP_US, xyz, np.stack([yaw_quaternion(a) for a in yaw]))
        st = {k: np.asarray(v, dtype=np.float64)[steps] for k, v in scene.ego_status.items()}
        zero = np.zeros(len(steps))
        # planning frame (x right, y forward) -> ego frame (x forward, y left): (x, y) -> (y, -x)
        writer.write_can(
            folder, steps * STEP_US,
            np.stack([st["vy"], -st["vx"], zero], 1),
            np.stack([st["ay"], -st["ax"], zero], 1),
            np.stack([zero, zero, st["yaw_rate"]], 1),
        )  # fmt: skip
        count = scene.num_keyframes if keyframes is None else min(int(keyframes), scene.num_keyframes)
        for k in range(count):
            rendered, _ = ds.render(scene, [k])
            rgb = (
                torch.round(rendered.rgb[0] * 255.0).to(torch.uint8).permute(0, 2, 3, 1).numpy()
            )  # (N, H, W, 3)
            stamp = int(scene.keyframe_steps[k]) * STEP_US
            for name, image in zip(cam_rig.names, rgb):
                Image.fromarray(image).save(writer.frame_path(folder, name, stamp, ".png"))
        folders.append(folder)
    return folders
