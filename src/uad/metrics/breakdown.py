"""NoAvg L2 and collision on the samples a per-sample flag marks vs the others, DDP-safe.

The synthetic town marks the samples where its expert brakes for an obstacle (`meta[i]["braking"]`):
the plans a non-visual baseline cannot make, since nothing but the cameras shows the obstacle. This
metric splits the NoAvg protocol (UniAD) on such a flag. States are sums of per-sample numerators
and sample counts (float64, reduced by sum), as in `PlanningMetrics`, so any split over batches and
ranks gives the same numbers.

`compute()`: {f"{flag}/noavg/l2_1s" .. "l2_avg", "col_*", "col_point_*", "n"} and the same under
f"not_{flag}/"; NaN for a group without samples.
"""

from __future__ import annotations

import torch
from torchmetrics import Metric

from uad.metrics.aggregate import HORIZONS, PROTOCOL_KEYS, divisors, finalize, sample_terms
from uad.metrics.per_step import collisions_uniad, l2_per_step

_QUANTITIES = ("l2", "col", "col_point")


def flags_of(batch: dict, flag: str) -> torch.Tensor | None:
    """bool [B] from `meta[i][flag]`, or None when the batch's samples do not all carry the flag."""
    meta = batch.get("meta")
    if not meta or not all(isinstance(m, dict) and flag in m for m in meta):
        return None
    return torch.tensor([bool(m[flag]) for m in meta], device=batch["gt_traj"].device)


def ground_truth_flags(batch: dict) -> torch.Tensor:
    """bool [B]: the samples whose evaluation-only keys hold ground truth. A source without it (a raw
    log: empty occupancy and boundary) sets `meta[i]["ground_truth"] = False`; no flag means it has it."""
    meta = batch.get("meta") or [{}] * batch["gt_traj"].shape[0]
    return torch.tensor(
        [not isinstance(m, dict) or bool(m.get("ground_truth", True)) for m in meta],
        device=batch["gt_traj"].device,
    )


class FlagBreakdown(Metric):
    """`update(pred [B, T, 2], batch, flags bool [B])`; batch with gt_traj, gt_traj_mask, occupancy."""

    full_state_update = False
    higher_is_better = False
    is_differentiable = False

    def __init__(self, flag: str = "braking", **kwargs):
        super().__init__(**kwargs)
        self.flag = flag
        self.groups = (flag, f"not_{flag}")
        zeros = torch.zeros
        self.add_state("sums", zeros(2, len(_QUANTITIES), len(HORIZONS), dtype=torch.float64), "sum")
        self.add_state("counts", zeros(2, dtype=torch.float64), dist_reduce_fx="sum")

    def update(self, pred: torch.Tensor, batch: dict, flags: torch.Tensor) -> None:
        for key in ("gt_traj", "gt_traj_mask", "occupancy"):
            if key not in batch:
                raise KeyError(f"FlagBreakdown.update: batch has no key {key!r} (keys: {sorted(batch)})")
        gt, mask = batch["gt_traj"], batch["gt_traj_mask"]
        if flags.shape != (gt.shape[0],):
            raise ValueError(
                f"FlagBreakdown.update: flags {self.flag!r} have shape {tuple(flags.shape)}, "
                f"expected ({gt.shape[0]},)"
            )
        pred = pred.detach().to(gt.dtype)
        l2 = l2_per_step(pred, gt, mask)
        nums, _, weight = sample_terms(l2, collisions_uniad(pred, gt, batch["occupancy"]), mask, "uniad")
        flags = flags.to(device=weight.device, dtype=torch.bool)
        for gi, member in enumerate((flags, ~flags)):
            w = weight * member  # (B,)
            for qi, name in enumerate(_QUANTITIES):
                self.sums[gi, qi] += (nums[name] * w[:, None]).sum(0)
            self.counts[gi] += w.sum()

    def compute(self) -> dict:
        out = {}
        for gi, group in enumerate(self.groups):
            key = f"{group}/{PROTOCOL_KEYS['uniad']}"
            for qi, name in enumerate(_QUANTITIES):
                div = divisors("uniad", name).to(self.sums.device)
                values = finalize(self.sums[gi, qi], div, self.counts[gi], name)
                out.update({f"{key}/{k}": v for k, v in values.items()})
            out[f"{key}/n"] = float(self.counts[gi])
        return out
