"""Training-time noise on the ego status the model reads: an option for closed-loop driving.

A planner that reads ego status learns, open loop, to extrapolate it. Closed loop, its own plan sets
the next reading: each slightly slow plan lowers the speed the next one is conditioned on, and the
car ends standing (docs/closed_loop.md). Perturbing the reading (never the trajectory to imitate)
makes the best plan the one the scene supports rather than a copy of the reading, as the noisy-input
regression pulls towards what the other inputs say.
"""

from __future__ import annotations

import torch


def perturb_ego_status(status: torch.Tensor, speed: float, accel: float, yaw_rate: float) -> torch.Tensor:
    """(vx, vy, ax, ay, yaw rate, speed) [B, 6] -> a perturbed copy [B, 6] (torch's global RNG).

    The velocity and the speed are scaled by one factor 1 + speed * N(0, 1) per sample (clamped at 0,
    so the direction of travel and speed = |v| hold); acceleration and yaw rate get additive
    N(0, accel^2) and N(0, yaw_rate^2) noise (m/s^2, rad/s).
    """
    b = status.shape[0]
    noise = lambda n: torch.randn(b, n, device=status.device, dtype=status.dtype)  # noqa: E731
    factor = (1.0 + speed * noise(1)).clamp(min=0.0)  # (B, 1)
    return torch.cat(
        [
            status[:, 0:2] * factor,
            status[:, 2:4] + accel * noise(2),
            status[:, 4:5] + yaw_rate * noise(1),
            status[:, 5:6] * factor,
        ],
        -1,
    )
