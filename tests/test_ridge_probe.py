"""The ridge probe (`uad.metrics.ridge_probe`): a linear target is found, noise is not."""

from __future__ import annotations

import numpy as np
import pytest

from uad.metrics.ridge_probe import ridge_r2


def test_ridge_r2_finds_a_linear_target_and_not_noise():
    rng = np.random.default_rng(0)
    x, x_val = rng.normal(size=(400, 8)), rng.normal(size=(200, 8))
    w = rng.normal(size=(8, 3))
    assert ridge_r2(x, x @ w + 5.0, x_val, x_val @ w + 5.0, lam=1e-3) == pytest.approx(1.0, abs=1e-6)
    noise, noise_val = rng.normal(size=(400, 3)), rng.normal(size=(200, 3))
    assert -0.1 < ridge_r2(x, noise, x_val, noise_val, lam=1.0) < 0.05
    with pytest.raises(ValueError, match="ridge_r2: 400 / 199 feature rows for 400 / 200 targets"):
        ridge_r2(x, noise, x_val[:199], noise_val, lam=1.0)
