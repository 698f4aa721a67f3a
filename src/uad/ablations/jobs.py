"""The jobs of an ablation multirun: which row and seed each job dir ran, and what it left behind.

A job dir `<multirun>/<num>/` names its row in `.hydra/overrides.yaml` (`+rows/<table>=<row>`) and its
seed in `.hydra/config.yaml` (or a `seed=` override). A job that finished has `metrics.json` (and
`per_sample.npz`, `train_terms.json` since those exist); one that failed has neither, and the last
line of its `error.txt` (written by `uad.train.main`) says why. A job that reused a twin run
(`uad.run_reuse`) holds copies of the twin's files and a `reused.json` naming it. A second job of the
same (row, seed) is ignored and listed as such.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import yaml

from uad.ablations import Table, table_of
from uad.callbacks.train_terms import read_train_terms
from uad.metrics import per_sample
from uad.open_loop import Evaluation, read_metrics


@dataclass
class Job:
    path: Path
    row: str
    seed: int | None
    evaluation: Evaluation | None  # from metrics.json; None = the job failed
    error: str = ""
    reused_from: str | None = None
    ignored: str = ""  # why the job is not counted (a second job of the same row and seed)

    @property
    def metrics(self) -> dict | None:
        """{row name: flat metrics}, None for a failed job."""
        return None if self.evaluation is None else self.evaluation.rows

    @cached_property
    def per_sample(self) -> dict | None:
        file = self.path / "per_sample.npz"
        return per_sample.load(file) if self.evaluation is not None and file.is_file() else None

    @cached_property
    def train_terms(self) -> dict | None:
        return read_train_terms(self.path / "train_terms.json")


def find_jobs(multirun: Path) -> tuple[Table, dict[str, list[Job]]]:
    """The table this multirun sweeps and its jobs by row key, each row's jobs in seed order."""
    if not multirun.is_dir():
        raise SystemExit(f"make_tables: {multirun} is not a directory")
    found: dict[str, list[Job]] = {}
    tables = set()
    dirs = sorted(
        (p for p in multirun.iterdir() if p.is_dir() and p.name.isdigit()), key=lambda p: int(p.name)
    )
    for job_dir in dirs:
        overrides_file = job_dir / ".hydra" / "overrides.yaml"
        if not overrides_file.is_file():
            continue
        overrides = yaml.safe_load(overrides_file.read_text()) or []
        pairs = [o.lstrip("+").split("=", 1) for o in overrides]
        rows = [(k.split("/", 1)[1], v) for k, v in pairs if k.startswith("rows/")]
        if len(rows) != 1:
            raise SystemExit(
                f"make_tables: {overrides_file} names {len(rows)} '+rows/<table>=<row>' overrides, need 1"
            )
        table, row = rows[0]
        tables.add(table)
        job = load_job(job_dir, row, job_seed(job_dir, dict(pairs)))
        same = [j for j in found.get(row, []) if j.seed == job.seed and not j.ignored]
        if same:
            job.ignored = f"a second job of row {row} seed {job.seed} (counted: {same[0].path.name})"
        found.setdefault(row, []).append(job)
    if not found:
        raise SystemExit(
            f"make_tables: no job dir with .hydra/overrides.yaml and a +rows/<table>=<row> override in {multirun}"
        )
    if len(tables) != 1:
        raise SystemExit(f"make_tables: {multirun} mixes tables {sorted(tables)}")
    table = table_of(tables.pop())
    for key in found:
        table.row(key)  # unknown rows are an error naming the table's rows
    for jobs in found.values():
        jobs.sort(key=lambda j: (j.seed is None, j.seed or 0))
    return table, found


def job_seed(job_dir: Path, overrides: dict) -> int | None:
    config = job_dir / ".hydra" / "config.yaml"
    if config.is_file():
        seed = (yaml.safe_load(config.read_text()) or {}).get("seed")
        if seed is not None:
            return int(seed)
    return int(overrides["seed"]) if "seed" in overrides else None


def load_job(job_dir: Path, row: str, seed: int | None = None) -> Job:
    reused = job_dir / "reused.json"
    source = json.loads(reused.read_text()).get("source") if reused.is_file() else None
    metrics_file = job_dir / "metrics.json"
    if metrics_file.is_file():
        return Job(job_dir, row, seed, read_metrics(metrics_file), reused_from=source)
    error_file = job_dir / "error.txt"  # written by uad.train.main when the job raised
    lines = error_file.read_text(errors="replace").strip().splitlines() if error_file.is_file() else []
    error = lines[-1].strip() if lines else ""
    return Job(job_dir, row, seed, None, error)


def finished(jobs: list[Job] | None) -> list[Job]:
    """The counted jobs of a row that left metrics (one per seed)."""
    return [j for j in jobs or [] if j.metrics is not None and not j.ignored]
