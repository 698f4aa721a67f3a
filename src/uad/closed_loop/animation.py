"""One GIF per route for a person: a BEV of the town around the ego beside its front camera.

BEV (ego-centred, heading up, `BEV_RANGE` metres ahead): the map raster (road, markings, sidewalk,
grass), the route still to drive (blue), actors as footprints (vehicles in their own colour,
pedestrians red, barriers and cones orange), the ego (green), the agent's current plan (yellow dots),
and every infraction so far as a red cross with its kind. The front camera is rendered for the
animation at `camera_size` (the agent's own images are too small to look at). A text bar gives time,
speed, command, route completion and the latest infraction. One frame per planning tick (2 Hz).
"""

from __future__ import annotations

import math

import numpy as np
from PIL import Image, ImageDraw

from uad.closed_loop.observation import frame_scene
from uad.data.synthetic.dataset import single_thread
from uad.data.synthetic.render import Renderer
from uad.data.synthetic.rig import CameraRig
from uad.data.synthetic.targets import to_frame
from uad.geometry import COMMAND_NAMES

MAP_COLOURS = np.array(
    [[78, 110, 60], [165, 160, 150], [70, 70, 76], [230, 230, 225], [220, 190, 60]], np.uint8
)
BEV_PIXELS, BEV_RANGE, BEV_BEHIND = 224, 48.0, 16.0  # px, m shown ahead, m shown behind
GROUP_COLOURS = {"pedestrian": (230, 40, 40), "barrier": (255, 140, 0), "building": (120, 100, 90)}
EGO, PLAN, ROUTE, CROSS, TEXT, ALERT, BACKGROUND = (
    (40, 220, 90),
    (255, 230, 0),
    (90, 150, 255),
    (255, 0, 0),
    (240, 240, 240),
    (255, 120, 120),
    (20, 20, 24),
)
DRAW_COLOURS = (
    *GROUP_COLOURS.values(),
    EGO,
    PLAN,
    ROUTE,
    CROSS,
    TEXT,
    ALERT,
    BACKGROUND,
    (0, 0, 0),
    (255, 60, 60),
)


class RouteAnimation:
    def __init__(self, title: str, camera_size=(96, 168), fps: float = 4.0):
        self.title, self.fps = title, float(fps)
        self.rig = CameraRig(tuple(camera_size), names=("CAM_FRONT",))
        self.renderer = Renderer(self.rig)
        self.frames: list[Image.Image] = []

    def frame(self, world, plan_world: np.ndarray, monitor, command: int, time: float) -> None:
        bev = self._bev(world, plan_world, monitor)
        with single_thread():
            rgb = self.renderer.render([frame_scene(world)]).rgb[0, 0]  # (3, h, w)
        cam = Image.fromarray((rgb.permute(1, 2, 0).numpy() * 255).round().astype(np.uint8))
        cam = cam.resize((round(cam.width * BEV_PIXELS / cam.height), BEV_PIXELS), Image.BILINEAR)
        canvas = Image.new("RGB", (BEV_PIXELS + cam.width, BEV_PIXELS + 30), BACKGROUND)
        canvas.paste(bev, (0, 0))
        canvas.paste(cam, (BEV_PIXELS, 0))
        draw = ImageDraw.Draw(canvas)
        rc = 100.0 * monitor.progress / monitor.length
        last = [i for i in monitor.infractions if i.kind != "outside_route_lanes"] or monitor.infractions
        note = f" | {last[-1].kind} {last[-1].actor_class} @ {last[-1].time:.1f}s" if last else ""
        draw.text(
            (4, BEV_PIXELS + 2),
            f"{self.title}  t={time:5.1f}s  v={world.ego_speed:4.1f} m/s  cmd={COMMAND_NAMES[int(command)]}  RC={rc:5.1f}%{note}",
            fill=TEXT,
        )
        draw.text((4, BEV_PIXELS + 16), monitor.end or "", fill=ALERT)
        self.frames.append(canvas)

    def _bev(self, world, plan_world, monitor) -> Image.Image:
        pose, res = world.ego_pose, (BEV_RANGE + BEV_BEHIND) / BEV_PIXELS
        cols = (np.arange(BEV_PIXELS) + 0.5) * res - 0.5 * BEV_PIXELS * res  # x right
        rows = BEV_RANGE - (np.arange(BEV_PIXELS) + 0.5) * res  # y forward, top row first
        x, y = np.meshgrid(cols, rows)
        a = pose[2] - math.pi / 2
        wx, wy = pose[0] + math.cos(a) * x - math.sin(a) * y, pose[1] + math.sin(a) * x + math.cos(a) * y
        r = world.raster
        ci, ri = (
            np.floor((wx - r.origin[0]) / r.res).astype(int),
            np.floor((wy - r.origin[1]) / r.res).astype(int),
        )
        inside = (ri >= 0) & (ri < r.classes.shape[0]) & (ci >= 0) & (ci < r.classes.shape[1])
        cls = np.where(
            inside, r.classes[ri.clip(0, r.classes.shape[0] - 1), ci.clip(0, r.classes.shape[1] - 1)], 0
        )
        image = Image.fromarray(MAP_COLOURS[cls])
        draw = ImageDraw.Draw(image)

        def px(points_world):
            p = to_frame(np.asarray(points_world, dtype=np.float64).reshape(-1, 2), pose)
            return [(float(u / res + BEV_PIXELS / 2), float((BEV_RANGE - v) / res)) for u, v in p]

        s0 = int((monitor.start + monitor.progress) / world.route.path.step)
        s1 = int((monitor.start + monitor.length) / world.route.path.step) + 1
        route = world.route.path.points[s0:s1:4]
        if len(route) > 1:
            draw.line(px(route), fill=ROUTE, width=2)
        xy, yaw, _ = world.actor_state()
        for a in np.flatnonzero(np.hypot(*(xy - np.array(pose[:2])).T) < 1.5 * BEV_RANGE):
            group = _group(world.names[a])
            colour = GROUP_COLOURS.get(group) or tuple(int(c * 255) for c in world.colours[a])
            draw.polygon(
                px(_corners(xy[a], world.sizes[a, 0], world.sizes[a, 1], yaw[a])),
                fill=colour,
                outline=(0, 0, 0),
            )
        ego = world.ego_box()
        draw.polygon(px(_corners(ego[:2], ego[2], ego[3], ego[4])), fill=EGO, outline=(0, 0, 0))
        for u, v in px(plan_world):
            draw.ellipse((u - 2, v - 2, u + 2, v + 2), fill=PLAN)
        for inf in monitor.infractions:
            if inf.kind == "outside_route_lanes":
                continue
            (u, v) = px([[inf.x, inf.y]])[0]
            draw.line((u - 5, v - 5, u + 5, v + 5), fill=CROSS, width=2)
            draw.line((u - 5, v + 5, u + 5, v - 5), fill=CROSS, width=2)
            draw.text((u + 6, v - 6), inf.kind.replace("collision_", ""), fill=(255, 60, 60))
        return image

    def save(self, path) -> None:
        """GIF with one palette for all frames: the drawing colours exactly, the rest from the camera
        (a per-frame adaptive palette merges the small ego box into the grass)."""
        if not self.frames:
            raise ValueError(f"animation {self.title!r}: no frames to write to {path}")
        keys = [tuple(int(v) for v in c) for c in MAP_COLOURS] + list(DRAW_COLOURS)
        sample = self.frames[len(self.frames) // 2].quantize(256 - len(keys), dither=Image.Dither.NONE)
        rest = sample.getpalette()[: 3 * (256 - len(keys))]
        palette = Image.new("P", (1, 1))
        palette.putpalette([v for c in keys for v in c] + rest)
        frames = [f.quantize(palette=palette, dither=Image.Dither.NONE) for f in self.frames]
        frames[0].save(path, save_all=True, append_images=frames[1:], duration=int(1000 / self.fps), loop=0)


def _group(name: str) -> str:
    from uad.classes import CLASS_TO_GROUP

    return CLASS_TO_GROUP[name]


def _corners(centre, length, width, yaw) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]]) * 0.5 * np.array([length, width])
    return np.asarray(centre) + local @ np.array([[c, s], [-s, c]])
