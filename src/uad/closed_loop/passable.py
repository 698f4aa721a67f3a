"""Nothing blocks a lane for good in a closed-loop town.

The town has one lane each way and no overtaking. In a 20 s open-loop scene a parked truck half on
the kerb (too wide to pass) or a truck behind road works that narrow its lane only makes the expert
wait; on a 250 m route it blocks the route for every agent, the expert included, and everything
queued behind it. So a closed-loop world leaves out the parked vehicles that leave less than the
IDM's blocking margin (plus `PASS_MARGIN`: the IDM measures from its 2 m look-ahead points, this test
from the nearest path point, so a borderline one would still stop a mover) beside any mover's path,
and its background vehicles' corridor test uses at
most `SQUEEZE_WIDTH` of their width, so they squeeze past road works (which, on the ego's route,
narrow the lane by at most 0.45 m and never block the ego).
"""

from __future__ import annotations

import numpy as np

from uad.data.synthetic.traffic import BLOCK_MARGIN

SQUEEZE_WIDTH = 2.0  # m
PASS_MARGIN = 0.3  # m of clearance beyond the IDM's blocking margin that a parked vehicle must leave


def blocks_a_lane(xy, yaw: float, length: float, width: float, paths: list) -> bool:
    """Whether a footprint (centre xy, yaw, length, width) leaves less than BLOCK_MARGIN + PASS_MARGIN
    beside one of `paths`: (Path, width of the mover following it)."""
    p = np.asarray(xy, dtype=np.float64)
    for path, mover_width in paths:
        d = ((path.points - p) ** 2).sum(1)
        i = int(np.argmin(d))
        if d[i] > 100.0:  # nowhere near this path
            continue
        rel, h = p - path.points[i], path.heading[i]
        lateral = abs(-rel[0] * np.sin(h) + rel[1] * np.cos(h))
        half = abs(0.5 * length * np.sin(yaw - h)) + abs(0.5 * width * np.cos(yaw - h))
        if lateral - half - 0.5 * mover_width < BLOCK_MARGIN + PASS_MARGIN:
            return True
    return False
