"""Run records: what a result needs to be traced and compared, in one small JSON per run.

Every `train.py`, `eval.py` and `scripts/closed_loop.py` run writes `record.json` into its run
directory: the kind of run, the command line, the git commit it started from (and whether the tree
had uncommitted changes then), the seed, the budget (steps asked for and done, wall seconds), the
machine (CPU model with its family, model and stepping, cores, torch version and threads, GPU), the
config fingerprint (`uad.run_reuse`) where a training config has one, and the run's metrics (flat).
Training is not bit-reproducible across CPUs, so two runs of one recipe and seed on two machines are
two records, never one number. A results document quotes records copied into the repository
(`docs/results/records/`), each with the command that regenerates the table it stands in.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

import torch

from uad.benchmarks.machine import cpu_model

RECORD = "record.json"
KINDS = ("train", "eval", "closed_loop")


def machine() -> dict:
    """The machine a run ran on: what decides whether two runs of one config are comparable."""
    return {
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "gpu": torch.cuda.get_device_name(0) if torch.cuda.is_available() else None,
        "torch": torch.__version__,
        "threads": torch.get_num_threads(),
        "python": platform.python_version(),
    }


def git_state(repo: Path | None = None) -> dict:
    """{commit, dirty} of the code that ran (None where there is no git checkout)."""
    repo = repo or Path(__file__).resolve().parents[2]

    def git(*args):
        out = subprocess.run(["git", *args], cwd=repo, capture_output=True, text=True, timeout=10)
        return out.stdout.strip() if out.returncode == 0 else None

    try:
        commit = git("rev-parse", "HEAD")
        status = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.TimeoutExpired):
        return {"commit": None, "dirty": None}
    return {"commit": commit, "dirty": None if status is None else bool(status)}


# the code that ran is the code at start (a commit made while a long run trains is not its code):
# read once, when the run first imports this module
STARTED_WITH = git_state()


def write_record(run_dir, kind: str, metrics: dict, **fields) -> Path:
    """`<run_dir>/record.json` for a run of `kind` with its `metrics` and any other `fields`
    (seed, budget, fingerprint, data, ...)."""
    if kind not in KINDS:
        raise ValueError(f"run record: kind must be one of {list(KINDS)}, got {kind!r}")
    record = {
        "kind": kind,
        "command": " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
        "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        **STARTED_WITH,
        "machine": machine(),
        **fields,
        "metrics": metrics,
    }
    path = Path(run_dir) / RECORD
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(record, indent=2, default=str))
    return path


def read_record(path) -> dict:
    """A record file (or a run directory holding one), with its kind checked."""
    path = Path(path)
    path = path / RECORD if path.is_dir() else path
    if not path.is_file():
        raise FileNotFoundError(f"run record: {path} does not exist")
    record = json.loads(path.read_text())
    if record.get("kind") not in KINDS:
        raise ValueError(f"run record: {path} has kind {record.get('kind')!r}, not one of {list(KINDS)}")
    return record
