"""Polylines resampled at a fixed arc-length step: the one path representation of the town.

Lanes, routes, sidewalks and connectors are all `Path`s, so vehicles, pedestrians and the ego expert
look positions up the same way (linear interpolation in arc length, headings unwrapped along the path).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def arc_length(points: np.ndarray) -> np.ndarray:
    """Cumulative arc length of points [P, 2] -> [P] (starts at 0)."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(seg)])


def resample(points: np.ndarray, step: float) -> np.ndarray:
    """Points [P, 2] -> points at uniform arc-length spacing `step` (the last point is kept)."""
    s = arc_length(points)
    n = max(int(np.floor(s[-1] / step)), 1)
    query = np.append(np.arange(n) * step, s[-1])
    return np.stack([np.interp(query, s, points[:, 0]), np.interp(query, s, points[:, 1])], axis=1)


def tangents(points: np.ndarray) -> np.ndarray:
    """Unit tangents [P, 2] (central differences, one-sided at the ends)."""
    d = np.gradient(points, axis=0)
    return d / np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-9)


def offset(points: np.ndarray, distance: float) -> np.ndarray:
    """Shift a polyline sideways; positive `distance` is to the right of the direction of travel."""
    t = tangents(points)
    right = np.stack([t[:, 1], -t[:, 0]], axis=1)
    return points + distance * right


def trim(points: np.ndarray, start: float, end: float) -> np.ndarray:
    """The part of a polyline between arc lengths `start` and `end` (interpolated end points)."""
    s = arc_length(points)
    inner = points[(s > start) & (s < end)]
    a = np.array([np.interp(start, s, points[:, 0]), np.interp(start, s, points[:, 1])])
    b = np.array([np.interp(end, s, points[:, 0]), np.interp(end, s, points[:, 1])])
    return np.concatenate([a[None], inner, b[None]], axis=0)


def bezier(p0: np.ndarray, t0: np.ndarray, p3: np.ndarray, t3: np.ndarray, reach: float, n: int = 24):
    """Cubic Bezier from p0 (heading t0) to p3 (heading t3); reach = control-point distance."""
    p1, p2 = p0 + reach * t0, p3 - reach * t3
    u = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - u) ** 3 * p0 + 3 * (1 - u) ** 2 * u * p1 + 3 * (1 - u) * u**2 * p2 + u**3 * p3


@dataclass
class Path:
    """A polyline at uniform spacing `step`: points [S, 2], unwrapped heading [S], curvature [S]."""

    points: np.ndarray
    step: float

    def __post_init__(self):
        d = np.gradient(self.points, axis=0)
        self.heading = np.unwrap(np.arctan2(d[:, 1], d[:, 0]))
        self.curvature = np.gradient(self.heading) / self.step

    @classmethod
    def from_points(cls, points: np.ndarray, step: float = 0.5) -> Path:
        return cls(resample(np.asarray(points, dtype=np.float64), step), step)

    @property
    def length(self) -> float:
        return (len(self.points) - 1) * self.step

    def at(self, s):
        """Position [..., 2] and heading [...] at arc lengths s (clamped to the path)."""
        u = np.clip(np.asarray(s, dtype=np.float64) / self.step, 0.0, len(self.points) - 1.0)
        i = np.minimum(np.floor(u).astype(int), len(self.points) - 2)
        f = (u - i)[..., None]
        xy = self.points[i] * (1 - f) + self.points[i + 1] * f
        return xy, self.heading[i] * (1 - f[..., 0]) + self.heading[i + 1] * f[..., 0]


def pad_paths(paths: list[Path]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Stack paths of one step into padded arrays: points [V, S, 2], heading [V, S], curvature [V, S].

    Padding repeats each path's last point (zero curvature), so look-ups past the end stay at the end.
    """
    size = max(len(p.points) for p in paths)
    points = np.stack([np.pad(p.points, ((0, size - len(p.points)), (0, 0)), mode="edge") for p in paths])
    heading = np.stack([np.pad(p.heading, (0, size - len(p.heading)), mode="edge") for p in paths])
    curvature = np.stack([np.pad(p.curvature, (0, size - len(p.curvature))) for p in paths])
    return points, heading, curvature
