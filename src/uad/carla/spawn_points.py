"""Which of the map's spawn points the ego and the background vehicles take, per episode, from a seed.

A seeded permutation of the spawn points: episode k starts the ego at the k-th (another place each
episode while there are points; it wraps around after that), and the background vehicles take the
points after it in the same permutation, so they never spawn on the ego. The same seed and map give
the same episodes.
"""

from __future__ import annotations

import numpy as np


def spawn_order(count: int, seed: int) -> list[int]:
    """A seeded permutation of the indices of `count` spawn points."""
    if count < 1:
        raise ValueError("CARLA collect: the map has no spawn points")
    return [int(i) for i in np.random.default_rng(seed).permutation(count)]


def episode_spawns(order: list[int], episode: int, background: int) -> tuple[int, list[int]]:
    """(ego spawn index, background spawn indices) of an episode; at most every other point is taken."""
    start = episode % len(order)
    rotated = order[start:] + order[:start]
    return rotated[0], rotated[1 : 1 + background]
