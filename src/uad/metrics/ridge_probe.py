"""A ridge-regression probe: how much of a target a feature set predicts linearly, as R² on held-out data.

Why: a plan head that outputs no correction may have features with nothing to correct by, or may
fail to use what they hold; fitting a linear map on training samples and scoring it on val samples
tells the two apart (`scripts/residual_probe.py`).
"""

from __future__ import annotations

import numpy as np


def ridge_r2(
    x_train: np.ndarray, y_train: np.ndarray, x_val: np.ndarray, y_val: np.ndarray, lam: float
) -> float:
    """x [N, F], y [N, D] -> R² on val of a ridge fit on train (features standardised on train, an
    intercept, penalty lam); 1 = predicted exactly, 0 = no better than the train mean, < 0 = worse."""
    if len(x_train) != len(y_train) or len(x_val) != len(y_val):
        raise ValueError(
            f"ridge_r2: {len(x_train)} / {len(x_val)} feature rows for {len(y_train)} / {len(y_val)} targets"
        )
    mean, std = x_train.mean(0), x_train.std(0) + 1e-6
    a = np.c_[(x_train - mean) / std, np.ones(len(x_train))]
    a_val = np.c_[(x_val - mean) / std, np.ones(len(x_val))]
    penalty = lam * np.eye(a.shape[1])
    penalty[-1, -1] = 0.0  # the intercept is not shrunk
    weights = np.linalg.solve(a.T @ a + penalty, a.T @ y_train)
    residual = ((y_val - a_val @ weights) ** 2).sum()
    total = ((y_val - y_train.mean(0)) ** 2).sum()
    return float(1.0 - residual / max(total, 1e-12))
