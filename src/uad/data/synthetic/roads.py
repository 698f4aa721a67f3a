"""Procedural road network: a grid of blocks with T junctions, curved segments, lanes and routes.

World frame: x east, y north, z up, metres. Nodes are intersections; every edge is a two-way road
with one 3.5 m lane per direction (right-hand traffic). Some grid edges are removed so that 4-way
and T intersections mix (every node keeps degree >= 3 except the grid corners), and some long edges
bulge sideways (a raised-cosine offset, straight where it meets the nodes) to give curved segments.
Lanes stop `JUNCTION` metres before a node centre; turns are cubic Bezier connectors.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from uad.data.synthetic.polyline import Path, bezier, offset, trim

LANE_WIDTH = 3.5
ROAD_HALF = LANE_WIDTH  # one lane each way
SIDEWALK = 3.0
JUNCTION = ROAD_HALF + 3.0  # lanes end here (node centre distance); crosswalks and fillets fit inside
STRAIGHT, LEFT_TURN, RIGHT_TURN = "straight", "left", "right"


@dataclass
class RoadNetwork:
    nodes: np.ndarray  # [N, 2]
    edges: list  # (u, v) with u < v
    centerlines: list  # per edge, [P, 2] from node u to node v
    bulge: np.ndarray  # [E] sideways amplitude (m, + = left of u->v)
    neighbours: dict = field(default_factory=dict)  # node -> list of (other node, edge index)

    def __post_init__(self):
        self.neighbours = {n: [] for n in range(len(self.nodes))}
        for e, (u, v) in enumerate(self.edges):
            self.neighbours[u].append((v, e))
            self.neighbours[v].append((u, e))
        self._lanes = {}

    def centerline(self, u: int, v: int, e: int) -> np.ndarray:
        """Centreline of edge e oriented from u to v."""
        line = self.centerlines[e]
        return line if self.edges[e][0] == u else line[::-1]

    def lane(self, u: int, v: int, e: int) -> np.ndarray:
        """Lane polyline of directed edge u -> v (right of the centreline, trimmed at both junctions)."""
        if (u, v) not in self._lanes:
            line = offset(self.centerline(u, v, e), LANE_WIDTH / 2)
            length = np.linalg.norm(np.diff(line, axis=0), axis=1).sum()
            self._lanes[(u, v)] = trim(line, JUNCTION, length - JUNCTION)
        return self._lanes[(u, v)]

    def directed_edges(self) -> list:
        return [(u, v, e) for e, (a, b) in enumerate(self.edges) for u, v in ((a, b), (b, a))]

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        pts = np.concatenate(self.centerlines)
        return pts.min(0), pts.max(0)


def turn_kind(t_in: np.ndarray, t_out: np.ndarray) -> str:
    cross = t_in[0] * t_out[1] - t_in[1] * t_out[0]
    return LEFT_TURN if cross > 0.5 else RIGHT_TURN if cross < -0.5 else STRAIGHT


def generate_network(rng: np.random.Generator, lines: int = 5) -> RoadNetwork:
    """A `lines` x `lines` grid with block sizes 50-120 m, a few removed edges and curved edges."""
    xs = np.concatenate([[0.0], np.cumsum(rng.uniform(50.0, 120.0, lines - 1))])
    ys = np.concatenate([[0.0], np.cumsum(rng.uniform(50.0, 120.0, lines - 1))])
    xs, ys = xs - xs.mean(), ys - ys.mean()
    nodes = np.array([[x, y] for y in ys for x in xs])
    idx = np.arange(lines * lines).reshape(lines, lines)  # [row (y), col (x)]
    edges = [(idx[r, c], idx[r, c + 1]) for r in range(lines) for c in range(lines - 1)]
    edges += [(idx[r, c], idx[r + 1, c]) for r in range(lines - 1) for c in range(lines)]
    degree = np.bincount(np.array(edges).ravel(), minlength=len(nodes))
    removed = set()
    for e in rng.permutation(len(edges))[: int(rng.integers(2, 6)) * 3]:
        u, v = edges[e]
        if len(removed) >= 5 or degree[u] <= 3 or degree[v] <= 3:
            continue
        removed.add(int(e))
        degree[u] -= 1
        degree[v] -= 1
    edges = [edges[e] for e in range(len(edges)) if e not in removed]
    centerlines, bulge = [], np.zeros(len(edges))
    for e, (u, v) in enumerate(edges):
        a, b = nodes[u], nodes[v]
        length = float(np.linalg.norm(b - a))
        if length > 75.0 and rng.random() < 0.3:
            bulge[e] = rng.uniform(4.0, 9.0) * rng.choice([-1.0, 1.0])
        s = np.linspace(0.0, length, int(np.ceil(length)) + 1)
        t = (b - a) / length
        left = np.array([-t[1], t[0]])
        lateral = bulge[e] * 0.5 * (1.0 - np.cos(2.0 * np.pi * s / length))
        centerlines.append(a + s[:, None] * t + lateral[:, None] * left)
    return RoadNetwork(nodes, edges, centerlines, bulge)


@dataclass
class Route:
    """A path through the network plus the turns on it (arc length of each connector start, kind)."""

    path: Path
    turns: list  # (s_start, s_end, kind)
    lanes: list  # (s_start, s_end, (u, v, e)): the lane segments on the path, in order


def connector(net: RoadNetwork, a: int, u: int, e_in: int, b: int, e_out: int) -> tuple[np.ndarray, str]:
    """Connector polyline from lane a->u to lane u->b and its turn kind."""
    lane_in, lane_out = net.lane(a, u, e_in), net.lane(u, b, e_out)
    t_in = lane_in[-1] - lane_in[-2]
    t_out = lane_out[1] - lane_out[0]
    t_in, t_out = t_in / np.linalg.norm(t_in), t_out / np.linalg.norm(t_out)
    kind = turn_kind(t_in, t_out)
    radius = {STRAIGHT: JUNCTION, LEFT_TURN: JUNCTION + LANE_WIDTH / 2, RIGHT_TURN: JUNCTION - LANE_WIDTH / 2}
    reach = 0.5523 * radius[kind] if kind != STRAIGHT else JUNCTION * 0.66
    return bezier(lane_in[-1], t_in, lane_out[0], t_out, reach), kind


def random_route(
    net: RoadNetwork,
    rng: np.random.Generator,
    start: tuple,
    start_s: float,
    min_length: float,
    p_straight: float = 0.75,
    step: float = 0.5,
) -> Route:
    """Random walk from directed edge `start` at arc length `start_s`: straight with p_straight when
    possible, otherwise a uniform turn; never a U-turn (the grid has no dead ends)."""
    u, v, e = start
    pieces = [trim(net.lane(u, v, e), start_s, 1e9)]
    length = float(np.linalg.norm(np.diff(pieces[0], axis=0), axis=1).sum())
    turns, lanes = [], [(-start_s, length, start)]
    while length < min_length:
        options = [(w, f) for w, f in net.neighbours[v] if w != u]
        conns = [connector(net, u, v, e, w, f) for w, f in options]
        kinds = [k for _, k in conns]
        if STRAIGHT in kinds and rng.random() < p_straight:
            pick = kinds.index(STRAIGHT)
        else:
            turning = [i for i, k in enumerate(kinds) if k != STRAIGHT] or list(range(len(kinds)))
            pick = turning[int(rng.integers(len(turning)))]
        conn, kind = conns[pick]
        seg = float(np.linalg.norm(np.diff(conn, axis=0), axis=1).sum())
        turns.append((length, length + seg, kind))
        (w, f) = options[pick]
        lane = net.lane(v, w, f)
        pieces += [conn[1:-1], lane]
        lane_length = float(np.linalg.norm(np.diff(lane, axis=0), axis=1).sum())
        lanes.append((length + seg, length + seg + lane_length, (v, w, f)))
        length += seg + lane_length
        u, v, e = v, w, f
    return Route(Path.from_points(np.concatenate(pieces), step), turns, lanes)
