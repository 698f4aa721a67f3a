"""Paired differences between two rows of a table, with a bootstrap confidence interval.

Why paired: every row of a table is evaluated on the same val samples, and most of the spread of a
per-sample L2 comes from the sample (a sharp turn is hard for every row). The difference sample by
sample cancels that, so a 5 % effect can stand out of a few hundred samples where two unpaired means
cannot tell it from luck.

Method (`paired_difference`): for each seed that both rows ran, the per-sample values (NoAvg, from
`per_sample.npz`: `uad.metrics.per_sample.sample_values`) are matched by sample token, optionally
restricted to one command's samples (collision: always to the samples with ground truth), and d_i =
row_i - reference_i. The estimate is the mean over seeds of the mean over samples of d. The interval is
a two-level percentile bootstrap over seeds and samples: `n_boot` times, draw as many seeds as were
paired, with replacement (the training runs), for each draw resample that seed's samples with
replacement (the val split), take each draw's mean and average the draws; the 2.5th and 97.5th
percentiles of those replicates bound the 95 % interval. So a seed that points the other way widens the
interval: with three seeds, all three draws take one and the same seed in 1 replicate of 27 per seed
(3.7 %, more than a 2.5 % tail), so each bound reaches about the most extreme seed's estimate and an
interval excludes 0 only when the seeds agree. With one seed only the samples are resampled. The RNG is
numpy's default generator seeded with `rng_seed` (default 0), seeds in sorted order, so the same files
give the same interval.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uad.ablations.jobs import Job, finished
from uad.geometry.driving import COMMAND_NAMES
from uad.metrics.per_sample import MODEL, sample_values

CHUNK = 256  # bootstrap replicates drawn at once (bounds memory at B x samples)


@dataclass(frozen=True)
class Paired:
    mean: float  # mean over seeds of the mean paired difference
    low: float  # 95 % bootstrap interval
    high: float
    seeds: tuple  # the seeds both rows ran
    samples: int  # paired samples per seed (the smallest seed's count)
    per_seed: tuple = ()  # each seed's mean paired difference, in the order of `seeds`

    def cell(self, digits: int = 2) -> str:
        return f"{self.mean:+.{digits}f} [{self.low:+.{digits}f}, {self.high:+.{digits}f}]"

    def per_seed_cell(self, digits: int = 2) -> str:
        """The seeds' own estimates ("-0.05, +0.02, -0.08"): what the interval's seed level resamples."""
        return ", ".join(f"{d:+.{digits}f}" for d in self.per_seed)


def seed_values(jobs: list[Job] | None, metric: str, command: str | None = None, row: str = MODEL) -> dict:
    """{seed: (tokens [S], values [S])} of a table row's finished jobs that have per-sample files."""
    out = {}
    for job in finished(jobs):
        data = job.per_sample
        if data is None or row not in data["rows"]:
            continue
        values = sample_values(data["rows"][row], metric)
        keep = np.ones(len(values), dtype=bool)
        if command is not None:
            keep = data["command"] == COMMAND_NAMES.index(command)
        if metric.startswith("col"):  # a sample without ground truth has no collision to compare
            keep &= data["ground_truth"] == 1
        out[job.seed] = (data["token"][keep], values[keep])
    return out


def paired_difference(
    a: dict, b: dict, n_boot: int = 2000, rng_seed: int = 0, level: float = 0.95
) -> Paired | None:
    """a - b from two `seed_values` dicts, paired by (seed, token); None when no sample pairs."""
    diffs = {}
    for seed in sorted(set(a) & set(b), key=lambda s: (s is None, s or 0)):
        (ta, va), (tb, vb) = a[seed], b[seed]
        _, ia, ib = np.intersect1d(ta, tb, return_indices=True)
        if len(ia):
            diffs[seed] = va[ia] - vb[ib]
    if not diffs:
        return None
    rng = np.random.default_rng(rng_seed)
    seeds = list(diffs.values())
    n = len(seeds)
    # which paired seed each of the n draws of a replicate takes: (B, n); one seed is always itself
    drawn = np.zeros((n_boot, 1), dtype=int) if n == 1 else rng.integers(0, n, size=(n_boot, n))
    replicates = np.zeros(n_boot)
    for column in drawn.T:
        for k, d in enumerate(seeds):
            takes = column == k
            replicates[takes] += _resampled_means(d, int(takes.sum()), rng) / drawn.shape[1]
    tail = (1 - level) / 2 * 100
    low, high = np.percentile(replicates, [tail, 100 - tail])
    per_seed = tuple(float(d.mean()) for d in seeds)
    samples = min(len(d) for d in seeds)
    return Paired(float(np.mean(per_seed)), float(low), float(high), tuple(diffs), samples, per_seed)


def _resampled_means(d: np.ndarray, n_boot: int, rng: np.random.Generator) -> np.ndarray:
    """Means of `n_boot` resamples (with replacement, same size) of the per-sample differences d [S]."""
    means = np.empty(n_boot)
    for start in range(0, n_boot, CHUNK):
        size = min(CHUNK, n_boot - start)
        means[start : start + size] = d[rng.integers(0, len(d), size=(size, len(d)))].mean(1)
    return means


def compare(jobs, row: str, against: str, metric: str, command=None, n_boot=2000, rng_seed=0):
    """Paired difference of table rows `row - against` ({row key: [Job]}), None without per-sample data."""
    a = seed_values(jobs.get(row), metric, command)
    b = seed_values(jobs.get(against), metric, command)
    return paired_difference(a, b, n_boot, rng_seed)
