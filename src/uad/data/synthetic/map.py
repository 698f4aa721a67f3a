"""Road polygons (vector) and the map raster (road, markings, sidewalk, off-road) from one geometry.

The polygons feed the evaluation boundary (`drivable_boundary`) and the BEV preview; the raster
textures the renderer's ground plane. Both are derived from the same centrelines, so what the camera
sees as road is exactly what the metrics call road.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from PIL import Image, ImageDraw

from uad.data.synthetic.polyline import arc_length, offset, trim
from uad.data.synthetic.roads import JUNCTION, ROAD_HALF, SIDEWALK, RoadNetwork

OFFROAD, SIDEWALK_CLASS, ROAD, MARKING, CENTER_LINE = 0, 1, 2, 3, 4
FILLET = JUNCTION - ROAD_HALF  # corner radius of the kerb at junctions


def _strip(line: np.ndarray, half: float) -> np.ndarray:
    return np.concatenate([offset(line, -half), offset(line, half)[::-1]])


def _arms(net: RoadNetwork, node: int) -> list[int]:
    """Directions (0 east, 1 north, 2 west, 3 south) of the roads leaving a node."""
    arms = []
    for other, _ in net.neighbours[node]:
        d = net.nodes[other] - net.nodes[node]
        arms.append(int(np.round(np.arctan2(d[1], d[0]) / (np.pi / 2))) % 4)
    return arms


def _rot(q: int, pts: np.ndarray) -> np.ndarray:
    c, s = np.cos(q * np.pi / 2), np.sin(q * np.pi / 2)
    return pts @ np.array([[c, s], [-s, c]])


def _pieces(line: np.ndarray, half: float, piece: float = 12.0) -> list[np.ndarray]:
    """A road strip cut into overlapping pieces of `piece` metres: the union is the strip, and each
    piece has a small bounding box (polygon rasterisers test every cell of a polygon's box)."""
    length = arc_length(line)[-1]
    starts = np.arange(0.0, max(length - 1e-6, 1e-6), piece)
    return [_strip(trim(line, max(a - 0.05, 0.0), min(a + piece + 0.05, length)), half) for a in starts]


def road_polygons(net: RoadNetwork) -> list[np.ndarray]:
    """Road surface: each edge's strip (node to node, in pieces) plus kerb fillets at junction corners."""
    polys = [p for line in net.centerlines for p in _pieces(line, ROAD_HALF)]
    phi = np.linspace(-0.5 * np.pi, -np.pi, 7)
    c = ROAD_HALF + FILLET
    fillet = np.concatenate(
        [[[ROAD_HALF, ROAD_HALF]], np.stack([c + FILLET * np.cos(phi), c + FILLET * np.sin(phi)], 1)]
    )
    for node in range(len(net.nodes)):
        arms = _arms(net, node)
        for q in range(4):  # quadrant between arm q and arm q + 1
            if q in arms and (q + 1) % 4 in arms:
                polys.append(net.nodes[node] + _rot(q, fillet))
    return polys


def sidewalk_polygons(net: RoadNetwork) -> list[np.ndarray]:
    half = ROAD_HALF + SIDEWALK
    square = np.array([[-half, -half], [half, -half], [half, half], [-half, half]])
    return [_strip(line, half) for line in net.centerlines] + [n + square for n in net.nodes]


def _dashes(line: np.ndarray, dash: float, gap: float) -> list[np.ndarray]:
    s = arc_length(line)
    starts = np.arange(0.0, s[-1] - dash, dash + gap)
    return [trim(line, a, a + dash) for a in starts]


def marking_lines(net: RoadNetwork) -> tuple[list, list, list]:
    """(white edge lines, yellow dashed centre lines, crosswalk stripe polygons) in world metres."""
    edge_lines, centre, stripes = [], [], []
    for line in net.centerlines:
        length = arc_length(line)[-1]
        inner = trim(line, JUNCTION, length - JUNCTION)
        edge_lines += [offset(inner, ROAD_HALF - 0.25), offset(inner, -(ROAD_HALF - 0.25))]
        centre += _dashes(inner, 3.0, 3.0)
    for node in range(len(net.nodes)):
        for q in _arms(net, node):
            for w in np.arange(-ROAD_HALF + 0.4, ROAD_HALF - 0.3, 1.0):
                stripe = np.array(
                    [
                        [ROAD_HALF + 0.6, w],
                        [JUNCTION - 0.4, w],
                        [JUNCTION - 0.4, w + 0.5],
                        [ROAD_HALF + 0.6, w + 0.5],
                    ]
                )
                stripes.append(net.nodes[node] + _rot(q, stripe))
    return edge_lines, centre, stripes


@dataclass
class MapRaster:
    """Class raster of the town: `classes[row, col]` with row = (y - origin_y) / res (y grows with row)."""

    classes: np.ndarray  # uint8 [rows, cols]
    origin: np.ndarray  # world (x, y) of the raster corner
    res: float


def map_raster(net: RoadNetwork, res: float = 0.25, margin: float = 60.0) -> MapRaster:
    lo, hi = net.bounds
    origin = lo - margin
    size = np.ceil((hi - lo + 2 * margin) / res).astype(int)
    image = Image.new("L", (int(size[0]), int(size[1])), OFFROAD)
    draw = ImageDraw.Draw(image)

    def px(pts):
        return [tuple(p) for p in ((np.asarray(pts) - origin) / res).tolist()]

    for poly in sidewalk_polygons(net):
        draw.polygon(px(poly), fill=SIDEWALK_CLASS)
    for poly in road_polygons(net):
        draw.polygon(px(poly), fill=ROAD)
    edge_lines, centre, stripes = marking_lines(net)
    width = max(int(round(0.3 / res)), 1)
    for line in edge_lines:
        draw.line(px(line), fill=MARKING, width=width)
    for line in centre:
        draw.line(px(line), fill=CENTER_LINE, width=width)
    for poly in stripes:
        draw.polygon(px(poly), fill=MARKING)
    return MapRaster(np.array(image, dtype=np.uint8), origin.astype(np.float64), res)
