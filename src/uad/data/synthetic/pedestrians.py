"""Pedestrians: walk along a sidewalk, turn back at the block corners, sometimes cross the road.

They do not react to traffic (vehicles and the ego yield to them), so their tracks are closed-form
functions of time and are computed for the whole scene at once: no per-step Python loop.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uad.data.synthetic.polyline import Path
from uad.data.synthetic.roads import JUNCTION, ROAD_HALF, SIDEWALK

WALK_OFFSET = ROAD_HALF + SIDEWALK / 2  # sidewalk centre, from the road centreline


@dataclass
class Walker:
    """One pedestrian on the sidewalk of an edge (centreline `base`, oriented u -> v)."""

    base: Path
    side: float  # +1 right of u -> v, -1 left
    s0: float
    direction: float  # +1 along u -> v, -1 against
    speed: float  # walking speed (0 = standing)
    t_cross: float  # start of the crossing (inf = never)
    cross_speed: float


def walker_tracks(walkers: list[Walker], times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions [T, P, 2], yaw [T, P] and speed [T, P] of every walker at `times` [T]."""
    xy = np.zeros((len(times), len(walkers), 2))
    yaw = np.zeros((len(times), len(walkers)))
    speed = np.zeros((len(times), len(walkers)))
    for p, w in enumerate(walkers):
        lo, hi = JUNCTION - 1.0, w.base.length - JUNCTION + 1.0
        span = hi - lo
        duration = 2.0 * WALK_OFFSET / w.cross_speed
        crossing = np.clip(times - w.t_cross, 0.0, duration)  # time spent crossing so far
        walked = w.s0 + w.direction * w.speed * (times - crossing) - lo
        phase = np.mod(walked, 2.0 * span)
        s = lo + span - np.abs(phase - span)  # triangle wave: back and forth between the corners
        forward = np.where(phase < span, 1.0, -1.0) * np.sign(w.direction)
        lateral = w.side * WALK_OFFSET * (1.0 - 2.0 * crossing / duration)
        centre, heading = w.base.at(s)
        right = np.stack([np.sin(heading), -np.cos(heading)], axis=-1)
        xy[:, p] = centre + lateral[:, None] * right
        is_crossing = (crossing > 0) & (crossing < duration)
        walk_yaw = heading + np.where(forward > 0, 0.0, np.pi)
        yaw[:, p] = np.where(is_crossing, heading + w.side * np.pi / 2, walk_yaw)
        speed[:, p] = np.where(is_crossing, w.cross_speed, w.speed)
    return xy, yaw, speed
