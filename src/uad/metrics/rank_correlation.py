"""Does open loop rank checkpoints as closed loop does? Spearman's rho with a bootstrap interval.

The field's open question (open-loop L2 and collision against closed-loop driving score) is asked
over checkpoints: each is one point (its open-loop val metric, its DS on a route set). With a handful
of checkpoints one rho says little, so the interval is a percentile bootstrap over the checkpoints:
`n_boot` times, draw as many checkpoints as there are, with replacement, and take rho of the draw;
draws in which either variable is constant have no rank correlation and are left out (their number is
returned). The RNG is numpy's default generator seeded with `rng_seed`, so the same points give the
same interval.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import rankdata


@dataclass(frozen=True)
class RankCorrelation:
    rho: float
    low: float
    high: float
    points: int
    draws: int  # bootstrap draws with a defined rho (of n_boot)

    def cell(self) -> str:
        return f"{self.rho:+.2f} [{self.low:+.2f}, {self.high:+.2f}] (n = {self.points})"


def spearman(x: np.ndarray, y: np.ndarray) -> float:
    """Spearman's rho: Pearson's correlation of the average ranks (ties share their mean rank)."""
    rx, ry = rankdata(x), rankdata(y)
    rx, ry = rx - rx.mean(), ry - ry.mean()
    scale = np.sqrt((rx**2).sum() * (ry**2).sum())
    return float((rx * ry).sum() / scale) if scale > 0 else float("nan")


def rank_correlation(x, y, n_boot: int = 2000, rng_seed: int = 0) -> RankCorrelation:
    """rho of x [N] and y [N] and its 95 % percentile bootstrap interval over the N points."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1 or len(x) < 3:
        raise ValueError(
            f"rank correlation: needs two equal-length 1-D series of >= 3 points, got {x.shape}, {y.shape}"
        )
    rho = spearman(x, y)
    if not np.isfinite(rho):
        raise ValueError("rank correlation: a series is constant, so it has no ranks to correlate")
    rng = np.random.default_rng(rng_seed)
    draws = [spearman(x[i], y[i]) for i in rng.integers(0, len(x), size=(n_boot, len(x)))]
    draws = np.array([d for d in draws if np.isfinite(d)])
    low, high = np.percentile(draws, [2.5, 97.5])
    return RankCorrelation(rho, float(low), float(high), len(x), len(draws))
