"""Cells over seeds: each metric of a row is the mean over its finished seeds, printed "mean ± std".

The std is the sample standard deviation over seeds (ddof = 1): the spread of the training outcome
for one configuration, which a single run cannot show. With one seed the cell is the plain value.
A row without numbers is a `Status` ("missing": no job ran it; "failed": every job failed); a row with
some failed seeds averages the others, and its seed count says so.
"""

from __future__ import annotations

import math

import numpy as np

from uad.ablations.jobs import Job, finished
from uad.open_loop import MODEL_ROW


class MeanStd(float):
    """A float (the mean over seeds) that carries the std and the number of seeds it was made from;
    `uad.metrics.tables` prints it as "mean ± std" when n > 1."""

    std: float
    n: int

    def __new__(cls, values):
        values = [float(v) for v in values]
        obj = super().__new__(cls, float(np.mean(values)) if values else math.nan)
        obj.std = float(np.std(values, ddof=1)) if len(values) > 1 else math.nan
        obj.n = len(values)
        return obj


class Status(dict):
    """A row without numbers: every metric cell reads the status; sample counts (a property of the
    split, the same for every job) come from a job that finished, for headers that show them."""

    def __init__(self, status: str, counts: dict | None = None):
        super().__init__()
        self.status, self.counts = status, counts or {}

    def get(self, key, default=None):
        return self.counts.get(key) if is_count(key) else self.status


def is_count(key: str) -> bool:
    return key.rsplit("/", 1)[-1].startswith("n")


def mean_over_seeds(rows: list[dict], keep=("",)) -> dict:
    """{key: MeanStd} over the flat metric dicts of several seeds (keys they all have, prefix in keep);
    None for a metric some seed could not measure (null: no ground truth), as in metrics.json."""
    keys = [k for k in rows[0] if k.startswith(keep) and all(k in r for r in rows)]
    return {k: None if any(r[k] is None for r in rows) else MeanStd([r[k] for r in rows]) for k in keys}


def row_metrics(jobs: list[Job] | None, keep=("",), counts: dict | None = None, title: str = MODEL_ROW):
    """The model row (or row `title` of metrics.json) of a table row over its seeds, or a Status."""
    done = finished(jobs)
    if not jobs:
        return Status("missing", counts)
    if not done:
        return Status("failed", counts)
    return mean_over_seeds([j.metrics[title] for j in done], keep)


def same_input_metrics(jobs: list[Job] | None) -> tuple[str | None, dict]:
    """(title, metrics over seeds) of the row's same-input baseline; a Status where there is none."""
    done = finished(jobs)
    if not done:
        return None, Status("missing" if not jobs else "failed")
    title = done[0].evaluation.same_input_row
    if not title:
        return None, Status("-")
    return title, mean_over_seeds([j.metrics[title] for j in done if title in j.metrics])


def seed_cell(jobs: list[Job] | None) -> str:
    """How many seeds the row's cells average: "3", or "2/3" when a seed failed."""
    counted = [j for j in jobs or [] if not j.ignored]
    done = finished(jobs)
    return (
        "-" if not counted else str(len(done)) if len(done) == len(counted) else f"{len(done)}/{len(counted)}"
    )


def sample_counts(jobs: dict[str, list[Job]]) -> dict:
    done = next((d[0].metrics[MODEL_ROW] for d in map(finished, jobs.values()) if d), {})
    return {k: v for k, v in done.items() if is_count(k)}


def baseline_rows(jobs: dict[str, list[Job]]) -> dict[str, dict]:
    """Every baseline row of the first row that finished, over its seeds (baselines do not depend on
    the row's model, only on the seed of their own fit)."""
    done = next((d for d in map(finished, jobs.values()) if d), [])
    if not done:
        return {}
    names = [n for n in done[0].metrics if n != MODEL_ROW]
    return {n: mean_over_seeds([j.metrics[n] for j in done if n in j.metrics]) for n in names}


def train_term_cell(jobs: list[Job] | None, term: str, tex: bool = False) -> str:
    """Mean over seeds of a logged training term's last-N-steps mean (train_terms.json), "-" without."""
    values = [
        j.train_terms["mean"][term] for j in finished(jobs) if j.train_terms and term in j.train_terms["mean"]
    ]
    if not values:
        return "-"
    cell = MeanStd(values)
    sep = r"$\pm$" if tex else " ± "
    return f"{cell:.2e}" + (f"{sep}{cell.std:.1e}" if cell.n > 1 else "")
