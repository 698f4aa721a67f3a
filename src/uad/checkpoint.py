"""Checkpoint paths and the model-config check that keeps eval honest."""

from __future__ import annotations

import glob
import os
from pathlib import Path

import torch


def resolve_ckpt_path(ckpt_path: str | None, log_dir: str, task_name: str, run_name: str) -> str | None:
    """A checkpoint file, a run directory (its checkpoints/last.ckpt), or "last": the newest
    last.ckpt among runs of this run_name. Raises naming what was looked for."""
    if ckpt_path in (None, "", "null"):
        return None
    if ckpt_path == "last":
        pattern = os.path.join(log_dir, task_name, str(run_name), "**", "checkpoints", "last.ckpt")
        found = sorted(glob.glob(pattern, recursive=True), key=os.path.getmtime)
        if not found:
            raise FileNotFoundError(f"ckpt_path=last: no checkpoint matches {pattern}")
        return found[-1]
    path = Path(ckpt_path)
    if path.is_dir():
        for candidate in (path / "checkpoints" / "last.ckpt", path / "last.ckpt"):
            if candidate.is_file():
                return str(candidate)
        raise FileNotFoundError(f"ckpt_path={ckpt_path}: directory has no checkpoints/last.ckpt")
    if not path.is_file():
        raise FileNotFoundError(f"ckpt_path={ckpt_path}: no such checkpoint file")
    return str(path)


def run_dir_of(ckpt_path: str) -> Path:
    """The run directory a checkpoint was written into (parent of its checkpoints/ folder)."""
    path = Path(ckpt_path).resolve()
    return path.parent.parent if path.parent.name == "checkpoints" else path.parent


def load_checkpoint(ckpt_path: str) -> dict:
    return torch.load(ckpt_path, map_location="cpu", weights_only=False)


def flatten(d: dict, prefix: str = "") -> dict:
    out = {}
    for key, value in d.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            out.update(flatten(value, f"{name}."))
        else:
            out[name] = value
    return out


# keys that say where weights came from or how the model runs, not what it computes: a checkpoint
# trained on another machine or with compile on still matches
# model settings read at evaluation and driving only (no weight depends on them): the closed-loop
# agent may set them over its checkpoint's (closed_loop.yaml's `uad_model`)
INFERENCE_KEYS = (
    "ground_contact.stop_threshold",
    "ground_contact.stop_half_width",
    "ground_contact.stop_margin",
    "ground_contact.stop_groups",
)
NON_ARCHITECTURE_KEYS = (
    "backbone.checkpoint",
    "backbone.weights_dir",
    "backbone.trunk_cache",
    "compile",
    "channels_last",
    *INFERENCE_KEYS,
)


def config_differences(saved: dict, current: dict) -> list[str]:
    """Human-readable list of model-config keys whose values differ (architecture keys only). A key
    that one side lacks and `UADConfig` knows compares as its default (a checkpoint of older code)."""
    from uad.model.config import UADConfig

    defaults = flatten(UADConfig().to_dict())
    a, b = ({**defaults, **flatten(c)} for c in (saved, current))
    diffs = []
    for key in sorted(set(a) | set(b)):
        if key in NON_ARCHITECTURE_KEYS:
            continue
        va, vb = a.get(key, "<missing>"), b.get(key, "<missing>")
        if _normalise(va) != _normalise(vb):
            diffs.append(f"model.{key}: checkpoint={va!r} config={vb!r}")
    return diffs


def _normalise(value):
    return list(value) if isinstance(value, tuple) else value


def close_finished_epoch(checkpoint: dict) -> bool:
    """Make a checkpoint saved at the end of an epoch resume at the start of the next one.

    A checkpoint written in `on_train_epoch_end` records the epoch as processed but not completed,
    with the epoch loop's batch counters at the epoch's last batch. With `max_steps` set, Lightning
    (2.6) treats every resume as a mid-epoch restart: it re-enters the finished epoch, finds no
    batches left, counts it processed a second time and stops early at `max_epochs` (see
    Lightning-AI/pytorch-lightning#19617 for the same loop-state family). Marking the epoch completed
    and zeroing the per-epoch batch counters gives the state an uninterrupted run has at the next
    epoch's start. Returns whether the checkpoint was changed.
    """
    fit = checkpoint.get("loops", {}).get("fit_loop")
    if not fit:
        return False
    epochs, batches = fit["epoch_progress"], fit["epoch_loop.batch_progress"]
    done = epochs["current"]
    ended_epoch = done["ready"] == done["started"] == done["processed"] == done["completed"] + 1
    if not (ended_epoch and batches.get("is_last_batch", False)):
        return False
    for counters in (epochs["current"], epochs["total"]):
        counters["completed"] = counters["processed"]
    for key in ("epoch_loop.batch_progress", "epoch_loop.scheduler_progress"):
        _zero(fit[key]["current"])
    optim = fit["epoch_loop.automatic_optimization.optim_progress"]["optimizer"]
    for key in ("step", "zero_grad"):
        _zero(optim[key]["current"])
    batches["is_last_batch"] = False
    return True


def _zero(counters: dict) -> None:
    for key in counters:
        counters[key] = 0
