"""Rigid transforms and ego-pose interpolation shared by the data sources (no devkit needed).

Poses are 4 x 4 matrices (frame -> world); quaternions are (w, x, y, z) as nuScenes stores them.
`interpolate_poses` is what a raw log needs to read its ego poses at any rate: the translation is
interpolated linearly and the rotation by slerp between the two poses that bracket each query time.
"""

from __future__ import annotations

import numpy as np


def rigid_inverse(transform: np.ndarray) -> np.ndarray:
    """Inverse of rigid transforms [..., 4, 4] (R^T, -R^T t): exact and cheaper than a general inverse."""
    out = np.zeros_like(transform)
    rot_t = np.swapaxes(transform[..., :3, :3], -1, -2)
    out[..., :3, :3] = rot_t
    out[..., :3, 3] = -(rot_t @ transform[..., :3, 3:4])[..., 0]
    out[..., 3, 3] = 1.0
    return out


def quaternion_matrices(q: np.ndarray) -> np.ndarray:
    """Rotation matrices [M, 3, 3] of unit quaternions [M, 4] (w, x, y, z)."""
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=1,
    )


def pose_matrices(translation: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """[M, 4, 4] from translations [M, 3] and quaternions [M, 4] (w, x, y, z)."""
    translation, quaternion = np.atleast_2d(translation), np.atleast_2d(quaternion)
    out = np.tile(np.eye(4), (len(translation), 1, 1))
    out[:, :3, :3] = quaternion_matrices(np.asarray(quaternion, dtype=np.float64))
    out[:, :3, 3] = translation
    return out


def slerp(q0: np.ndarray, q1: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Spherical interpolation of unit quaternions [M, 4] with weights w [M] in [0, 1] (shortest arc)."""
    q0 = q0 / np.linalg.norm(q0, axis=1, keepdims=True)
    q1 = q1 / np.linalg.norm(q1, axis=1, keepdims=True)
    dot = (q0 * q1).sum(1)
    q1 = np.where(dot[:, None] < 0, -q1, q1)  # q and -q are one rotation: take the short way
    dot = np.abs(dot).clip(max=1.0)
    angle = np.arccos(dot)
    small = angle < 1e-9
    sin = np.where(small, 1.0, np.sin(angle))
    a = np.where(small, 1 - w, np.sin((1 - w) * angle) / sin)
    b = np.where(small, w, np.sin(w * angle) / sin)
    out = a[:, None] * q0 + b[:, None] * q1
    return out / np.linalg.norm(out, axis=1, keepdims=True)


def interpolate_poses(
    times: np.ndarray, translation: np.ndarray, quaternion: np.ndarray, query: np.ndarray
) -> np.ndarray:
    """Poses [Q, 4, 4] at `query` times [Q] from increasing `times` [P] with translations [P, 3] and
    quaternions [P, 4]; every query must lie within [times[0], times[-1]] (the caller checks)."""
    query = np.asarray(query, dtype=np.float64)
    hi = np.searchsorted(times, query, side="left").clip(1, len(times) - 1)  # (Q,) right neighbour
    lo = hi - 1
    if len(times) == 1:
        lo = hi = np.zeros_like(hi)
    span = np.where(hi > lo, times[hi] - times[lo], 1.0)
    w = np.where(hi > lo, (query - times[lo]) / span, 0.0).clip(0.0, 1.0)
    xyz = translation[lo] + w[:, None] * (translation[hi] - translation[lo])
    exact_hi = w >= 1.0  # a query on a pose's own time returns that pose exactly
    quat = np.where(exact_hi[:, None], quaternion[hi], slerp(quaternion[lo], quaternion[hi], w))
    quat = np.where((w <= 0.0)[:, None], quaternion[lo], quat)
    xyz = np.where(exact_hi[:, None], translation[hi], xyz)
    return pose_matrices(xyz, quat)


def matrix_quaternion(rot: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w >= 0 of a rotation matrix [3, 3] (numerically stable branch)."""
    m = np.asarray(rot, dtype=np.float64)
    trace = np.trace(m)
    if trace > 0:
        s = 2.0 * np.sqrt(1.0 + trace)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(m)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + m[i, i] - m[j, j] - m[k, k])
        q = [0.0] * 4
        q[0] = (m[k, j] - m[j, k]) / s
        q[1 + i], q[1 + j], q[1 + k] = 0.25 * s, (m[j, i] + m[i, j]) / s, (m[k, i] + m[i, k]) / s
    q = np.array(q)
    q = q if q[0] >= 0 else -q
    return q / np.linalg.norm(q)


def yaw_quaternion(yaw: float) -> np.ndarray:
    """(w, x, y, z) of a rotation by `yaw` about +z."""
    return np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
