"""Vectorised torch ray caster for the rig's cameras: rgb, depth (camera z) and box-id buffers.

No Python loop over pixels or boxes: every (view, box) pair whose projected rectangle (see
`projection.image_rects`) contains pixel centres expands into (pixel, box) ray tests that run as one
batched slab test; the nearest hit per pixel wins through `scatter_reduce`. The ground plane
(z = -rig.lidar_height) is textured from the map raster in world coordinates, boxes are Lambert-shaded
with a few per-style details (windows, legs, stripes) so that classes look different, the sky is a
gradient and distance fog blends far surfaces into the horizon. Ray directions have unit camera z,
so a hit's ray parameter is its depth. Only elementwise ops and order-free reductions are used, so
the buffers are bit-identical across runs, processes and thread counts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import torch

from uad.data.synthetic.map import MapRaster
from uad.data.synthetic.projection import NEAR, box_corners, image_rects
from uad.data.synthetic.rig import CameraRig

PLAIN, VEHICLE, PEDESTRIAN, BARRIER, CONE, BUILDING = range(6)
GROUND_COLOURS = torch.tensor(
    [[0.30, 0.42, 0.22], [0.60, 0.58, 0.55], [0.30, 0.30, 0.32], [0.92, 0.92, 0.90], [0.90, 0.75, 0.20]]
)
GROUND_NOISE = torch.tensor([0.12, 0.05, 0.05, 0.02, 0.02])  # texture strength per map class
NOISE = torch.from_numpy(np.random.default_rng(7).uniform(-1.0, 1.0, (256, 256))).float().flatten()
SUN = np.array([0.35, 0.55, 0.76]) / np.linalg.norm([0.35, 0.55, 0.76])  # world frame
SKY_HORIZON, SKY_ZENITH = torch.tensor([0.82, 0.86, 0.90]), torch.tensor([0.42, 0.60, 0.85])
FOG_DISTANCE, GROUND_LIMIT = 320.0, 1500.0


@dataclass
class FrameScene:
    """What one frame shows: boxes [M, 7] (x, y, z, l, w, h, yaw) in that frame's planning frame,
    colours [M, 3], styles [M], the ego pose (x, y, yaw) in the world and the map raster."""

    boxes: np.ndarray
    colours: np.ndarray
    styles: np.ndarray
    ego_pose: tuple
    raster: MapRaster


@dataclass
class Rendered:
    rgb: torch.Tensor  # [Q, N, 3, H, W] in [0, 1]
    depth: torch.Tensor  # [Q, N, H, W] camera z (inf = sky)
    box_index: torch.Tensor  # [Q, N, H, W] long: row of the frame's boxes seen there (-1 ground / sky)
    coverage: list  # per frame, long [N, M]: pixels each box would cover without occlusion
    visible: list  # per frame, long [N, M]: pixels where each box is the nearest surface


def _slab(o: torch.Tensor, d: torch.Tensor, half: torch.Tensor):
    """Ray-vs-box in box coordinates: o, d, half [P, 3] -> entry t [P], exit t [P], entry axis [P]."""
    d = torch.where(d.abs() < 1e-12, torch.full_like(d, 1e-12), d)
    t1, t2 = (-half - o) / d, (half - o) / d
    lo, hi = torch.minimum(t1, t2), torch.maximum(t1, t2)
    t_in, axis = lo.max(dim=1)
    return t_in, hi.min(dim=1).values, axis


class Renderer:
    def __init__(self, rig: CameraRig):
        self.rig = rig
        h, w = rig.image_size
        k, rot = rig.intrinsics(), rig.rotations()
        u, v = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)  # pixel centres
        x = (u[None] - k[:, 0, 2, None, None]) / k[:, 0, 0, None, None]
        y = (v[None] - k[:, 1, 2, None, None]) / k[:, 1, 1, None, None]
        cam = np.stack([x, y, np.ones_like(x)], -1).reshape(len(k), -1, 3)  # (N, H*W, 3), camera z = 1
        self.dirs = torch.from_numpy(np.einsum("nij,npj->npi", rot, cam)).float()  # LiDAR frame
        self.origins = torch.from_numpy(rig.positions).float()  # (N, 3)
        self.lidar2cam, self.intrinsics = rig.lidar2cam(), k
        # per-rig constants: rays that reach the ground (and where, in the planning frame), sky, ray length
        down = torch.nonzero(self.dirs[..., 2] < -1e-6)  # (D, 2): camera, pixel
        d, o = self.dirs[down[:, 0], down[:, 1]], self.origins[down[:, 0]]
        t = (-rig.lidar_height - o[:, 2]) / d[:, 2]
        keep = t < GROUND_LIMIT
        self.ground_ray = down[keep, 0] * (h * w) + down[keep, 1]  # (D,) index into one frame's rays
        self.ground_t, self.ground_xy = t[keep], (o[:, :2] + t[:, None] * d[:, :2])[keep]
        flat = self.dirs.reshape(-1, 3)
        self.ray_norm = flat.norm(dim=1)
        up = (flat[:, 2] / self.ray_norm * 2.5).clamp(0.0, 1.0)[:, None]
        self.sky = SKY_HORIZON * (1 - up) + SKY_ZENITH * up  # (N*HW, 3)

    def render(self, frames: list[FrameScene]) -> Rendered:
        n_cam, (h, w) = len(self.rig.names), self.rig.image_size
        q_len, hw = len(frames), h * w
        dirs = self.dirs.repeat(q_len, 1, 1).reshape(-1, 3)  # (V*HW, 3), view v = q * N + n
        origins = self.origins.repeat(q_len, 1)  # (V, 3)
        colour, depth = self._ground(frames, dirs, origins)  # (V*HW, 3), (V*HW,)
        box_index = torch.full((q_len * n_cam * hw,), -1, dtype=torch.long)
        coverage = [torch.zeros(n_cam, len(f.boxes), dtype=torch.long) for f in frames]
        visible = [torch.zeros(n_cam, len(f.boxes), dtype=torch.long) for f in frames]
        crops = self._crops(frames)
        if crops is not None:
            owner, pix = self._expand(crops)
            o, d = self._local(crops, owner, pix, dirs, origins)
            t_in, t_out, _ = _slab(o, d, crops["half"][owner])
            hit = (t_out >= t_in) & (t_in > NEAR)
            t = torch.where(hit, t_in, torch.full_like(t_in, math.inf))
            depth.scatter_reduce_(0, pix, t, reduce="amin")
            # the nearest pair per pixel (ties: the highest pair index, a fixed rule)
            winner = hit & (t == depth[pix])
            best = torch.full_like(box_index, -1)
            best.scatter_reduce_(0, pix[winner], torch.arange(len(pix))[winner], reduce="amax")
            won = best[best >= 0]
            colour[pix[won]] = self._shade(crops, owner[won], o[won], d[won], t[won], frames)
            box_index[pix[won]] = crops["row"][owner[won]]
            n_crops = len(crops["row"])
            hits = torch.zeros(n_crops, dtype=torch.long).scatter_add_(0, owner, hit.long())
            wins = torch.bincount(owner[won], minlength=n_crops)
            for q in range(q_len):
                sel = crops["frame"] == q
                coverage[q][crops["cam"][sel], crops["row"][sel]] = hits[sel]
                visible[q][crops["cam"][sel], crops["row"][sel]] = wins[sel]
        colour = self._fog_and_sky(colour, depth, dirs)
        shape = (q_len, n_cam, h, w)
        rgb = colour.reshape(*shape, 3).permute(0, 1, 4, 2, 3).contiguous()
        return Rendered(rgb, depth.reshape(shape), box_index.reshape(shape), coverage, visible)

    def _crops(self, frames: list[FrameScene]) -> dict | None:
        """Per (frame, camera, box) with pixel centres inside the box's image rectangle: the pixel
        window and the box parameters."""
        h, w = self.rig.image_size
        parts = []
        for q, f in enumerate(frames):
            if len(f.boxes) == 0:
                continue
            rect, in_view = image_rects(box_corners(f.boxes), self.lidar2cam, self.intrinsics, (h, w))
            c0, c1 = np.ceil(rect[..., 0] - 0.5), np.floor(rect[..., 2] - 0.5)  # pixel centres inside
            r0, r1 = np.ceil(rect[..., 1] - 0.5), np.floor(rect[..., 3] - 0.5)
            c0, r0 = np.maximum(c0, 0), np.maximum(r0, 0)
            c1, r1 = np.minimum(c1, w - 1), np.minimum(r1, h - 1)
            cam, row = np.nonzero(in_view & (c1 >= c0) & (r1 >= r0))
            if len(cam):
                box = f.boxes[row]
                parts.append(
                    {
                        "frame": np.full(len(cam), q),
                        "cam": cam,
                        "row": row,
                        "c0": c0[cam, row],
                        "r0": r0[cam, row],
                        "cols": c1[cam, row] - c0[cam, row] + 1,
                        "rows": r1[cam, row] - r0[cam, row] + 1,
                        "centre": box[:, :3],
                        "half": box[:, 3:6] / 2,
                        "cos": np.cos(box[:, 6]),
                        "sin": np.sin(box[:, 6]),
                        "colour": f.colours[row],
                        "style": f.styles[row],
                    }
                )
        if not parts:
            return None
        crops = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
        out = {k: torch.from_numpy(np.ascontiguousarray(v)) for k, v in crops.items()}
        for k in ("frame", "cam", "row", "c0", "r0", "cols", "rows", "style"):
            out[k] = out[k].long()
        for k in ("centre", "half", "cos", "sin", "colour"):
            out[k] = out[k].float()
        return out

    def _expand(self, crops: dict) -> tuple[torch.Tensor, torch.Tensor]:
        """(crop index, global pixel index) of every ray test, [P] each."""
        h, w = self.rig.image_size
        area = crops["cols"] * crops["rows"]
        owner = torch.repeat_interleave(torch.arange(len(area)), area)  # (P,)
        local = torch.arange(len(owner)) - (torch.cumsum(area, 0) - area)[owner]
        row = crops["r0"][owner] + local // crops["cols"][owner]
        col = crops["c0"][owner] + local % crops["cols"][owner]
        view = crops["frame"][owner] * len(self.rig.names) + crops["cam"][owner]
        return owner, view * (h * w) + row * w + col

    def _local(self, crops, owner, pix, dirs, origins):
        """Ray origin and direction [P, 3] in the coordinates of the box each test is against."""
        view = pix // (self.rig.image_size[0] * self.rig.image_size[1])
        rel, d = origins[view] - crops["centre"][owner], dirs[pix]
        c, s = crops["cos"][owner], crops["sin"][owner]
        o = torch.stack([c * rel[:, 0] + s * rel[:, 1], c * rel[:, 1] - s * rel[:, 0], rel[:, 2]], 1)
        d = torch.stack([c * d[:, 0] + s * d[:, 1], c * d[:, 1] - s * d[:, 0], d[:, 2]], 1)
        return o, d

    def _shade(self, crops, box, o, d, t, frames) -> torch.Tensor:
        """Colour [W, 3] of the winning hits: per-style pattern x (ambient + Lambert)."""
        _, _, axis = _slab(o, d, crops["half"][box])
        p = o + t[:, None] * d  # hit point, box coordinates
        half, style = crops["half"][box], crops["style"][box]
        sign = -torch.sign(d.gather(1, axis[:, None]))[:, 0]
        normal = torch.zeros_like(p).scatter_(1, axis[:, None], sign[:, None])
        c, s = crops["cos"][box], crops["sin"][box]
        n_x, n_y = c * normal[:, 0] - s * normal[:, 1], s * normal[:, 0] + c * normal[:, 1]
        yaw = torch.tensor([f.ego_pose[2] - math.pi / 2 for f in frames])[crops["frame"][box]]
        sun_x = torch.cos(yaw) * SUN[0] + torch.sin(yaw) * SUN[1]  # world sun in the planning frame
        sun_y = -torch.sin(yaw) * SUN[0] + torch.cos(yaw) * SUN[1]
        light = 0.45 + 0.55 * (n_x * sun_x + n_y * sun_y + normal[:, 2] * float(SUN[2])).clamp(min=0.0)
        base = crops["colour"][box].clone()
        rel_z, side = p[:, 2] / half[:, 2], axis != 2
        height, across = p[:, 2] + half[:, 2], torch.where(axis == 0, p[:, 1], p[:, 0])

        def paint(mask, rgb):
            base[mask] = torch.tensor(rgb)

        paint((style == VEHICLE) & side & (rel_z > 0.15) & (rel_z < 0.75), (0.12, 0.15, 0.2))
        paint((style == VEHICLE) & (rel_z < -0.6), (0.07, 0.07, 0.07))
        paint((style == PEDESTRIAN) & (rel_z < -0.05), (0.15, 0.15, 0.22))
        paint((style == PEDESTRIAN) & (rel_z > 0.72), (0.85, 0.68, 0.55))
        paint((style == BARRIER) & (torch.remainder(p[:, 0] + half[:, 0], 0.9) < 0.45), (0.95, 0.95, 0.95))
        paint((style == CONE) & (rel_z > 0.0) & (rel_z < 0.35), (0.95, 0.95, 0.95))
        windows = (torch.remainder(height, 3.2) > 1.0) & (torch.remainder(height, 3.2) < 2.3)
        windows &= (
            (torch.remainder(across, 3.0) > 0.8) & (torch.remainder(across, 3.0) < 2.2) & (height > 1.0)
        )
        paint((style == BUILDING) & side & windows, (0.22, 0.27, 0.35))
        return base * light[:, None]

    def _ground(self, frames, dirs, origins):
        """Ground-plane colour and depth of every ray, (V*HW, 3) and (V*HW,): the rays that reach
        the ground (closer than GROUND_LIMIT) are fixed per rig, only the world texture changes."""
        px, py = self.ground_xy[:, 0], self.ground_xy[:, 1]
        pose = torch.tensor([f.ego_pose for f in frames], dtype=torch.float64)
        a = pose[:, 2:3] - math.pi / 2  # planning frame -> world rotation, (Q, 1)
        cos, sin = torch.cos(a).float(), torch.sin(a).float()
        wx = pose[:, 0:1].float() + cos * px - sin * py  # (Q, D)
        wy = pose[:, 1:2].float() + sin * px + cos * py
        raster = frames[0].raster
        classes = torch.from_numpy(raster.classes)
        col = torch.floor((wx - float(raster.origin[0])) / raster.res).long()
        row = torch.floor((wy - float(raster.origin[1])) / raster.res).long()
        inside = (row >= 0) & (row < classes.shape[0]) & (col >= 0) & (col < classes.shape[1])
        flat = row.clamp(0, classes.shape[0] - 1) * classes.shape[1] + col.clamp(0, classes.shape[1] - 1)
        cls = torch.where(inside, classes.flatten()[flat].long(), torch.zeros_like(flat))
        tex = NOISE[
            torch.remainder(torch.floor(wx / 0.4).long(), 256) * 256
            + torch.remainder(torch.floor(wy / 0.4).long(), 256)
        ]
        per_frame = self.dirs.shape[0] * self.dirs.shape[1]
        index = (torch.arange(len(frames))[:, None] * per_frame + self.ground_ray[None]).flatten()  # (Q*D,)
        colour = torch.zeros(len(frames) * per_frame, 3)
        depth = torch.full((len(frames) * per_frame,), math.inf)
        colour[index] = (GROUND_COLOURS[cls] * (1.0 + GROUND_NOISE[cls] * tex)[..., None]).reshape(-1, 3)
        depth[index] = self.ground_t.repeat(len(frames))
        return colour, depth

    def _fog_and_sky(self, colour, depth, dirs):
        q = depth.shape[0] // self.ray_norm.shape[0]
        fog = torch.exp(-(depth * self.ray_norm.repeat(q)) / FOG_DISTANCE)[:, None]  # 0 where depth is inf
        out = torch.where(
            torch.isinf(depth)[:, None], self.sky.repeat(q, 1), colour * fog + SKY_HORIZON * (1 - fog)
        )
        return out.clamp(0.0, 1.0)
