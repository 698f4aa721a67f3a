"""Per-sample NoAvg quantities of every evaluated row, so that two runs can be compared sample by sample.

`metrics.json` holds sums over the split; a paired comparison of two runs (`uad.ablations.paired`)
needs each sample's numbers. `PerSampleRecorder` keeps, per row (the model and each baseline), the
UniAD/NoAvg quantities of every step: L2 with masked steps counted 0 (`l2_per_step`) and the box
collision with the GT-collision exclusion and the validity mask applied (`aggregate.sample_terms`'
`col`), beside each sample's token, command, braking flag (-1 where the source has none) and
ground-truth flag (0 for a sample without occupancy, a raw log's: its `col` is not a measurement).
Averaging `l2[:, (1, 3, 5)]` over samples and horizons gives exactly `noavg/l2_avg` of metrics.json
(x 100 for `col` over the samples with ground truth -> `noavg/col_avg`), as NoAvg divides by all samples.

Under DDP each rank records its own samples; `gather()` collects them on every rank and keeps the first
record of each token (the distributed sampler repeats samples to even out the ranks), so the file is
keyed by token and the same on any number of ranks up to order.

File (`per_sample.npz`, written by `uad.open_loop.write_report`): `token` str [S], `command` int8 [S],
`braking` int8 [S], `ground_truth` int8 [S] (files without it: every sample has it), `rows` str [R] (row names: "model", then the baseline names), and per row
`l2__<row>` float32 [S, T], `col__<row>` bool [S, T].
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from uad.metrics.aggregate import HORIZONS, STEPS_PER_SECOND
from uad.metrics.breakdown import ground_truth_flags
from uad.metrics.per_step import collisions_uniad, l2_per_step

MODEL = "model"
HORIZON_INDEX = tuple(h * STEPS_PER_SECOND - 1 for h in HORIZONS)  # steps of 1 s, 2 s, 3 s: (1, 3, 5)
SAMPLE_KEYS = ("token", "command", "braking", "ground_truth")  # one value per sample, shared by the rows


class PerSampleRecorder:
    """`add_samples(batch)` once per batch, then `add(row, pred, batch)` for each row of that batch."""

    def __init__(self):
        self.reset()

    def reset(self) -> None:
        self.token: list[str] = []
        self.command: list[int] = []
        self.braking: list[int] = []
        self.ground_truth: list[int] = []
        self.rows: dict[str, dict[str, list]] = {}

    def __len__(self) -> int:
        return len(self.token)

    def add_samples(self, batch: dict) -> None:
        meta = batch.get("meta") or [{} for _ in range(batch["gt_traj"].shape[0])]
        start = len(self.token)
        self.token += [str(m.get("token", f"#{start + i}")) for i, m in enumerate(meta)]
        self.command += [int(c) for c in batch["command"].tolist()]
        self.braking += [int(bool(m["braking"])) if "braking" in m else -1 for m in meta]
        self.ground_truth += [int(g) for g in ground_truth_flags(batch).tolist()]

    def add(self, row: str, pred: torch.Tensor, batch: dict) -> None:
        gt, mask = batch["gt_traj"], batch["gt_traj_mask"]
        pred = pred.detach().to(gt.dtype)
        valid = mask > 0
        col = collisions_uniad(pred, gt, batch["occupancy"])
        record = self.rows.setdefault(row, {"l2": [], "col": []})
        record["l2"].append(l2_per_step(pred, gt, mask).float().cpu())  # (B, T)
        record["col"].append((col["box"] & ~col["gt_box"] & valid).cpu())  # (B, T)

    def result(self) -> dict:
        """{"token", "command", "braking", "ground_truth", "rows": {row: {"l2": [S, T], "col": [S, T]}}}
        as numpy."""
        rows = {}
        for name, record in self.rows.items():
            rows[name] = {k: torch.cat(v).numpy() for k, v in record.items()}
            if len(rows[name]["l2"]) != len(self.token):
                raise RuntimeError(
                    f"per-sample row {name!r} has {len(rows[name]['l2'])} samples, the split {len(self.token)}"
                )
        return {
            "token": np.array(self.token, dtype=str),
            "command": np.array(self.command, dtype=np.int8),
            "braking": np.array(self.braking, dtype=np.int8),
            "ground_truth": np.array(self.ground_truth, dtype=np.int8),
            "rows": rows,
        }

    def gather(self) -> dict:
        """`result()` over every DDP rank (first record of each token kept); this rank's alone otherwise."""
        local = self.result()
        if not (torch.distributed.is_available() and torch.distributed.is_initialized()):
            return local
        parts = [None] * torch.distributed.get_world_size()
        torch.distributed.all_gather_object(parts, local)
        return merge(parts)


def merge(parts: list[dict]) -> dict:
    """Concatenate recorder results, keeping the first record of each token."""
    token = np.concatenate([p["token"] for p in parts])
    _, first = np.unique(token, return_index=True)
    keep = np.sort(first)
    out = {k: np.concatenate([p[k] for p in parts])[keep] for k in SAMPLE_KEYS}
    names = parts[0]["rows"]
    out["rows"] = {
        n: {q: np.concatenate([p["rows"][n][q] for p in parts])[keep] for q in ("l2", "col")} for n in names
    }
    return out


def save(per_sample: dict, path: str | Path) -> None:
    arrays = {k: per_sample[k] for k in SAMPLE_KEYS}
    arrays["rows"] = np.array(list(per_sample["rows"]), dtype=str)
    for name, record in per_sample["rows"].items():
        arrays[f"l2__{name}"] = record["l2"].astype(np.float32)
        arrays[f"col__{name}"] = record["col"].astype(bool)
    np.savez_compressed(path, **arrays)


def load(path: str | Path) -> dict:
    """The dict `save` wrote (the layout of `PerSampleRecorder.result`)."""
    with np.load(path, allow_pickle=False) as data:
        out = {k: data[k] for k in SAMPLE_KEYS if k != "ground_truth"}
        has = "ground_truth" in data.files  # written before the flag: every source then had ground truth
        out["ground_truth"] = data["ground_truth"] if has else np.ones(len(out["token"]), dtype=np.int8)
        out["rows"] = {str(n): {"l2": data[f"l2__{n}"], "col": data[f"col__{n}"]} for n in data["rows"]}
    return out


def sample_values(record: dict, metric: str) -> np.ndarray:
    """One number per sample [S] from a row's record: `l2` / `col` = the NoAvg "Avg" (mean over the
    1 s, 2 s, 3 s steps; col in %), `l2_1s` .. `col_3s` = one horizon."""
    quantity, _, horizon = metric.partition("_")
    if quantity not in ("l2", "col") or horizon not in ("", "1s", "2s", "3s"):
        raise ValueError(f"unknown per-sample metric {metric!r} (l2, col, l2_1s .. l2_3s, col_1s .. col_3s)")
    steps = list(HORIZON_INDEX) if not horizon else [HORIZON_INDEX[int(horizon[0]) - 1]]
    values = record[quantity][:, steps].astype(np.float64).mean(1)
    return values * 100.0 if quantity == "col" else values
