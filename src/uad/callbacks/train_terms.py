"""Writes the mean of every logged training term over the last N steps to `train_terms.json`.

Why: a table row should say what its training did, not only where it ended, and the loggers differ
(TensorBoard events, wandb, CSV). The dreaming table (Tab. 4) prints each row's L_drm from this file:
a term that falls to ~1e-4 (the posterior collapsing onto the prior) teaches nothing, whatever the
row's metrics say. `scripts/make_tables.py` reads it; no logger has to be configured.

Values are the `train/*` entries of `trainer.callback_metrics` after each optimiser step (the step
values `UADLitModule.training_step` logs, reduced across DDP ranks with `sync_dist`), so the file
does not depend on `log_every_n_steps`. Layout: {"last_n": N, "steps": steps seen, "mean_last_n":
{name: mean over the last min(N, steps) steps}, "last": {name: value at the last step}}; names drop
the "train/" prefix (`drm`, `imi`, ...).
"""

from __future__ import annotations

import json
from collections import deque
from pathlib import Path

import lightning as L


class TrainTermsSummary(L.Callback):
    def __init__(self, path: str, last_n: int = 50):
        if last_n < 1:
            raise ValueError(f"TrainTermsSummary: last_n must be >= 1, got {last_n}")
        self.path, self.last_n = Path(path), int(last_n)
        self.history: dict[str, deque] = {}
        self.steps = 0

    def on_train_batch_end(self, trainer, pl_module, outputs, batch, batch_idx) -> None:
        self.steps += 1
        for key, value in trainer.callback_metrics.items():
            if key.startswith("train/") and not key.endswith("_epoch"):
                name = key[len("train/") :].removesuffix("_step")
                self.history.setdefault(name, deque(maxlen=self.last_n)).append(float(value))

    def summary(self) -> dict:
        return {
            "last_n": self.last_n,
            "steps": self.steps,
            "mean_last_n": {k: sum(v) / len(v) for k, v in sorted(self.history.items()) if v},
            "last": {k: v[-1] for k, v in sorted(self.history.items()) if v},
        }

    def on_train_end(self, trainer, pl_module) -> None:
        if trainer.is_global_zero and self.steps:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self.path.write_text(json.dumps(self.summary(), indent=2))


def read_train_terms(path: str | Path) -> dict | None:
    """`mean_last_n` of a train_terms.json plus its `last_n`, None when there is no such file."""
    path = Path(path)
    if not path.is_file():
        return None
    data = json.loads(path.read_text())
    return {"last_n": data.get("last_n"), "mean": data.get("mean_last_n", {})}
