"""Spearman's rho over checkpoints (open-loop metric against DS) and its bootstrap interval."""

import numpy as np
import pytest
from scipy.stats import spearmanr

from uad.metrics.rank_correlation import rank_correlation, spearman


def test_spearman_is_scipys_with_ties():
    x = np.array([0.81, 0.83, 0.83, 1.04, 1.06, 1.09])
    y = np.array([57.5, 52.0, 46.9, 12.0, 9.5, 13.1])
    assert spearman(x, y) == pytest.approx(spearmanr(x, y).statistic)


def test_interval_holds_rho_and_repeats_and_a_monotone_series_is_one():
    rng = np.random.default_rng(3)
    x = rng.normal(size=12)
    y = -2 * x + rng.normal(scale=0.8, size=12)
    r = rank_correlation(x, y)
    assert r.low <= r.rho <= r.high < 0 and r.points == 12 and 0 < r.draws <= 2000
    assert rank_correlation(x, y) == r  # same points, same interval
    assert rank_correlation(x, 5 * x + 1).rho == pytest.approx(1.0)
    assert r.cell().startswith(f"{r.rho:+.2f} [")


def test_too_few_or_constant_points_are_errors():
    with pytest.raises(ValueError, match=">= 3 points"):
        rank_correlation([1.0, 2.0], [3.0, 4.0])
    with pytest.raises(ValueError, match="a series is constant"):
        rank_correlation([1.0, 2.0, 3.0], [5.0, 5.0, 5.0])
