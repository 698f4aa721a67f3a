"""What the agent's car senses, as the batch of DESIGN.md §3 with only `MODEL_INPUT_KEYS`.

At every planning tick the cameras of the agent's rig are rendered from the ego's *actual* pose, with the same
renderer, rig, box conventions and 8-bit quantisation as `SyntheticTownDataset`; the queue keeps the
last `queue_length` ticks (0.5 s apart, oldest first) as in training, and at the start repeats the
oldest frame it has, as the data do at a scene start. `ego_motion` maps each queued frame into the
current one; `ego_status` is what a CAN bus gives: speed, acceleration and yaw rate of the last
10 Hz step (backward differences: the car knows no future), in the layout of `EGO_STATUS_FIELDS`.
An agent that reads no image (`render=False`) gets no `images` key and no rendering cost.
"""

from __future__ import annotations

import math
from collections import deque
from types import SimpleNamespace

import numpy as np
import torch

from uad.data import batch as contract
from uad.data.synthetic import targets
from uad.data.synthetic.dataset import BUILDING_RANGE, CLASS_STYLE, single_thread
from uad.data.synthetic.render import BUILDING, FrameScene, Renderer
from uad.data.synthetic.rig import LIDAR_HEIGHT, CameraRig


def frame_scene(world, render_range: float = 100.0, lidar_height: float = LIDAR_HEIGHT) -> FrameScene:
    """The boxes the renderer draws from the ego's current pose (as `SyntheticTownDataset.frame_scene`)."""
    pose = world.ego_pose
    xy, yaw, _ = world.actor_state()
    now = SimpleNamespace(actor_xy=xy[None], actor_yaw=yaw[None], sizes=world.sizes)  # one "keyframe"
    actors = targets.actor_boxes(now, 0, pose, lidar_height)
    ids = targets.in_range(actors, render_range)
    buildings = targets.building_boxes(world, pose, lidar_height)
    near = targets.in_range(buildings, BUILDING_RANGE)
    boxes = np.concatenate([actors[ids], buildings[near]])
    colours = np.concatenate([world.colours[ids], world.building_colours[near]])
    styles = np.concatenate([CLASS_STYLE[world.labels[ids]], np.full(len(near), BUILDING)])
    return FrameScene(boxes, colours, styles, pose, world.raster)


def relative_motion(pose: tuple, ref: tuple) -> np.ndarray:
    """[4, 4]: the planning frame of `pose` -> the planning frame of `ref` (as `targets.ego_motion`)."""
    out = np.eye(4)
    a = pose[2] - ref[2]
    out[:2, :2] = [[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]]
    out[:2, 3] = targets.to_frame(np.array(pose[:2]), ref)
    return out


class Observer:
    def __init__(
        self,
        image_size,
        queue_length: int = 2,
        render: bool = True,
        render_range: float = 100.0,
        rig="nuscenes",
    ):
        self.rig = CameraRig(tuple(image_size), rig=rig)
        self.queue_length, self.render, self.render_range = (
            int(queue_length),
            bool(render),
            float(render_range),
        )
        self.renderer = Renderer(self.rig) if self.render else None
        self.lidar2img = torch.from_numpy(self.rig.lidar2img()).float()  # (N, 4, 4)
        self.frames: deque = deque(maxlen=self.queue_length)  # (pose, images [N, 3, H, W] or None)
        self.last_rgb: torch.Tensor | None = None

    def record(self, world) -> None:
        """Sense the current frame (render the cameras) and push it onto the queue."""
        images = None
        if self.render:
            with single_thread():
                rgb = self.renderer.render(
                    [frame_scene(world, self.render_range, self.rig.lidar_height)]
                ).rgb[0]  # (N, 3, H, W)
            rgb_u8 = torch.round(rgb * 255.0).to(torch.uint8)
            self.last_rgb = rgb_u8
            images = contract.normalize_images(rgb_u8.float() / 255.0)
        self.frames.append((tuple(world.ego_pose), images))

    def batch(self, ego_status: np.ndarray, command: int, target_point=None) -> dict:
        """The model batch [B = 1] of the queue (the current frame is the last one recorded); with
        `target_point` [2] (the route's, `uad.data.synthetic.target_point`) that key too."""
        frames = list(self.frames)
        frames = [frames[0]] * (self.queue_length - len(frames)) + frames  # repeat the oldest at a start
        ref = frames[-1][0]
        out = {
            "lidar2img": self.lidar2img[None, None].repeat(1, self.queue_length, 1, 1, 1),
            "ego_motion": torch.from_numpy(np.stack([relative_motion(p, ref) for p, _ in frames])).float()[
                None
            ],
            "ego_status": torch.as_tensor(np.asarray(ego_status), dtype=torch.float32)[None],
            "command": torch.tensor([int(command)], dtype=torch.long),
        }
        if target_point is not None:
            out["target_point"] = torch.as_tensor(target_point, dtype=torch.float32).reshape(1, 2)
        if self.render:
            out["images"] = torch.stack([im for _, im in frames])[None]  # (1, Q, N, 3, H, W)
        return out


def ego_status(speed: float, accel: float, yaw_rate: float) -> np.ndarray:
    """[6] in `EGO_STATUS_FIELDS` order, planning frame (x right, y forward), as `ego_kinematics`."""
    values = {
        "vx": 0.0,
        "vy": speed,
        "ax": -speed * yaw_rate,
        "ay": accel,
        "yaw_rate": yaw_rate,
        "speed": speed,
    }
    return np.array([values[f] for f in contract.EGO_STATUS_FIELDS])
