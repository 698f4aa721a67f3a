"""Paired differences between two rows of a table, with a bootstrap confidence interval.

Why paired: every row of a table is evaluated on the same val samples, and most of the spread of a
per-sample L2 comes from the sample (a sharp turn is hard for every row). The difference sample by
sample cancels that, so a 5 % effect can stand out of a few hundred samples where two unpaired means
cannot tell it from luck.

Method (`paired_difference`): for each seed that both rows ran, the per-sample values (NoAvg, from
`per_sample.npz`: `uad.metrics.per_sample.sample_values`) are matched by sample token, optionally
restricted to one command's samples, and d_i = row_i - reference_i. The estimate is the mean over
seeds of the mean over samples of d. The interval is a percentile bootstrap: `n_boot` times, resample
each seed's samples with replacement (independently per seed, the same number of samples), take each
seed's mean and average the seeds; the 2.5th and 97.5th percentiles of those replicates bound the 95 %
interval. The RNG is numpy's default generator seeded with `rng_seed` (default 0), seeds in sorted
order, so the same files give the same interval. The seeds themselves are not resampled: with 3
seeds the interval is about sampling noise of the val split given those training runs, not a
statement over all possible seeds (the ± std of each cell shows that spread).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from uad.ablation_tables.jobs import Job, finished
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
        """The seeds' own estimates ("-0.05, +0.02, -0.08"): whether they agree in sign is what the
        interval, which does not resample seeds, leaves out."""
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
    replicates = np.zeros(n_boot)
    for d in diffs.values():
        means = np.empty(n_boot)
        for start in range(0, n_boot, CHUNK):
            size = min(CHUNK, n_boot - start)
            means[start : start + size] = d[rng.integers(0, len(d), size=(size, len(d)))].mean(1)
        replicates += means / len(diffs)
    tail = (1 - level) / 2 * 100
    low, high = np.percentile(replicates, [tail, 100 - tail])
    per_seed = tuple(float(d.mean()) for d in diffs.values())
    samples = min(len(d) for d in diffs.values())
    return Paired(float(np.mean(per_seed)), float(low), float(high), tuple(diffs), samples, per_seed)


def compare(jobs, row: str, against: str, metric: str, command=None, n_boot=2000, rng_seed=0):
    """Paired difference of table rows `row - against` ({row key: [Job]}), None without per-sample data."""
    a = seed_values(jobs.get(row), metric, command)
    b = seed_values(jobs.get(against), metric, command)
    return paired_difference(a, b, n_boot, rng_seed)
