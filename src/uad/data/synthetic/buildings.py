"""Buildings: cuboids filling each grid block behind the sidewalks, set back further where a curved
road bulges into the block. They are scenery (no class, instance id -1) but they occlude actors,
which is what makes the GT 2D boxes' visible fractions meaningful, and they give the cameras a city.
"""

from __future__ import annotations

import numpy as np

from uad.data.synthetic.roads import ROAD_HALF, SIDEWALK, RoadNetwork

FACADES = np.array(
    [
        [0.78, 0.72, 0.62],
        [0.62, 0.36, 0.28],
        [0.6, 0.6, 0.62],
        [0.85, 0.85, 0.82],
        [0.45, 0.55, 0.65],
        [0.7, 0.62, 0.5],
    ]
)
SETBACK = ROAD_HALF + SIDEWALK + 2.5  # from the road centreline


def _bulge_into(net: RoadNetwork, a: int, b: int, inside: np.ndarray) -> float:
    """How far the road between nodes a and b bulges towards `inside` (0 when there is no road)."""
    for other, e in net.neighbours[a]:
        if other == b:
            line = net.centerlines[e]
            mid = 0.5 * (net.nodes[a] + net.nodes[b])
            shift = line[len(line) // 2] - mid
            return float(max(np.dot(shift, inside - mid) / max(np.linalg.norm(inside - mid), 1e-9), 0.0))
    return 0.0


def generate_buildings(net: RoadNetwork, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Boxes [B, 7] (x, y, z, l, w, h, yaw) in the world frame (z = centre height above the ground
    plane) and facade colours [B, 3]."""
    xs, ys = np.unique(np.round(net.nodes[:, 0], 6)), np.unique(np.round(net.nodes[:, 1], 6))
    index = {(round(x, 6), round(y, 6)): n for n, (x, y) in enumerate(net.nodes)}
    boxes, colours = [], []
    for i in range(len(xs) - 1):
        for j in range(len(ys) - 1):
            corners = [
                index[(xs[i], ys[j])],
                index[(xs[i + 1], ys[j])],
                index[(xs[i + 1], ys[j + 1])],
                index[(xs[i], ys[j + 1])],
            ]
            centre = np.array([0.5 * (xs[i] + xs[i + 1]), 0.5 * (ys[j] + ys[j + 1])])
            # setback per side: south, east, north, west
            inset = [
                SETBACK + rng.uniform(0.0, 3.0) + _bulge_into(net, corners[k], corners[(k + 1) % 4], centre)
                for k in range(4)
            ]
            x0, x1 = xs[i] + inset[3], xs[i + 1] - inset[1]
            y0, y1 = ys[j] + inset[0], ys[j + 1] - inset[2]
            if x1 - x0 < 6.0 or y1 - y0 < 6.0:
                continue
            nx, ny = int(rng.integers(1, 4)), int(rng.integers(1, 3))
            gx, gy = np.linspace(x0, x1, nx + 1), np.linspace(y0, y1, ny + 1)
            for a in range(nx):
                for b in range(ny):
                    lx, ly = gx[a + 1] - gx[a] - 3.0, gy[b + 1] - gy[b] - 3.0
                    if lx < 4.0 or ly < 4.0:
                        continue
                    h = rng.uniform(6.0, 26.0)
                    cx, cy = 0.5 * (gx[a] + gx[a + 1]), 0.5 * (gy[b] + gy[b + 1])
                    boxes.append([cx, cy, h / 2, lx, ly, h, 0.0])
                    colours.append(FACADES[int(rng.integers(len(FACADES)))] * rng.uniform(0.85, 1.1))
    return np.array(boxes).reshape(-1, 7), np.clip(np.array(colours).reshape(-1, 3), 0, 1)
