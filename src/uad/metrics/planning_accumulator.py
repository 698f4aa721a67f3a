"""torchmetrics wrapper: accumulate every planning protocol, overall and per command, DDP-safe.

States are sums of per-sample numerators and sample counts (float64, `dist_reduce_fx="sum"`), so
the result is independent of how the dataset is split over batches and ranks.

`compute()` returns a flat dict of floats (L2 in metres, collision / intersection rates in percent):

    noavg/l2_1s .. noavg/l2_avg, noavg/col_1s .. noavg/col_avg, noavg/col_point_1s .. _avg, noavg/n
    temavg/...  (same keys)      bevplanner/... (same keys, plus int_1s .. int_avg, n_int)
    right/noavg/..., left/..., straight/...   (the same per command, when by_command)

`col` is the box collision the papers report, `col_point` the single-cell variant; `n` is the number
of samples the protocol averages over (all samples for NoAvg, future-valid ones otherwise). A group
without samples gives NaN.

Collision and intersection need ground truth (occupancy, road boundary) that not every source has: they
count only the samples that have it (`ground_truth_flags`), and where a group's samples have none
(a raw log) their values are None (null in metrics.json, "n/a" in the tables), never 0. L2 needs only
the trajectory and counts every sample.
"""

from __future__ import annotations

import torch
from torchmetrics import Metric

from uad.geometry.driving import COMMAND_NAMES
from uad.metrics.aggregate import (
    HORIZONS,
    PROTOCOL_KEYS,
    check_protocol,
    divisors,
    finalize,
    not_available,
    sample_terms,
)
from uad.metrics.breakdown import ground_truth_flags
from uad.metrics.per_step import (
    collisions_bevplanner,
    collisions_uniad,
    intersections_bevplanner,
    l2_per_step,
)

_QUANTITIES = ("l2", "col", "col_point")


class PlanningMetrics(Metric):
    """Open-loop planning metrics under NoAvg (UniAD), TemAvg (ST-P3/VAD) and BEV-Planner protocols.

    `update(pred, batch)`: pred [B, T, 2]; batch with gt_traj, gt_traj_mask, occupancy, command and
    optionally occupancy_fine (bool [B, T, 1000, 1000], else the 0.5 m occupancy is read upsampled)
    and drivable_boundary (bool [B, 1000, 1000], enables the intersection metric).
    """

    full_state_update = False
    higher_is_better = False
    is_differentiable = False

    def __init__(self, protocols=("uniad", "temavg", "bevplanner"), by_command: bool = True, **kwargs):
        super().__init__(**kwargs)
        for p in protocols:
            check_protocol(p)
        self.protocols = tuple(protocols)
        self.groups = ("all", *COMMAND_NAMES) if by_command else ("all",)
        g, p, h = len(self.groups), len(self.protocols), len(HORIZONS)
        zeros = torch.zeros
        self.add_state("sums", zeros(g, p, len(_QUANTITIES), h, dtype=torch.float64), dist_reduce_fx="sum")
        self.add_state("counts", zeros(g, p, dtype=torch.float64), dist_reduce_fx="sum")
        # the samples of `counts` with ground truth: the collision divisor
        self.add_state("gt_counts", zeros(g, p, dtype=torch.float64), dist_reduce_fx="sum")
        # intersection (BEV-Planner only), over the samples whose batch carried a boundary raster
        # (int_seen) and those of them with ground truth (int_counts)
        self.add_state("int_sums", zeros(g, h, dtype=torch.float64), dist_reduce_fx="sum")
        self.add_state("int_counts", zeros(g, dtype=torch.float64), dist_reduce_fx="sum")
        self.add_state("int_seen", zeros(g, dtype=torch.float64), dist_reduce_fx="sum")

    def update(self, pred: torch.Tensor, batch: dict) -> None:
        for key in ("gt_traj", "gt_traj_mask", "occupancy", "command"):
            if key not in batch:
                raise KeyError(f"PlanningMetrics.update: batch has no key {key!r} (keys: {sorted(batch)})")
        pred = pred.detach().to(batch["gt_traj"].dtype)
        gt, mask, occ = batch["gt_traj"], batch["gt_traj_mask"], batch["occupancy"]
        l2 = l2_per_step(pred, gt, mask)
        col_uniad = None
        if {"uniad", "temavg"} & set(self.protocols):
            col_uniad = collisions_uniad(pred, gt, occ)
        command = batch["command"].long()
        has_gt = ground_truth_flags(batch)
        members = [torch.ones_like(command, dtype=torch.bool)]
        members += [command == c for c in range(len(COMMAND_NAMES))][: len(self.groups) - 1]
        for pi, protocol in enumerate(self.protocols):
            inter = None
            if protocol == "bevplanner":
                cols = collisions_bevplanner(pred, gt, batch.get("occupancy_fine", occ))
                if batch.get("drivable_boundary") is not None:
                    inter = intersections_bevplanner(pred, gt, batch["drivable_boundary"])
            else:
                cols = col_uniad
            nums, _, weight = sample_terms(l2, cols, mask, protocol, inter)
            for gi, member in enumerate(members):
                w = weight * member  # (B,)
                w_gt = w * has_gt  # (B,)
                for qi, name in enumerate(_QUANTITIES):
                    self.sums[gi, pi, qi] += (nums[name] * (w if name == "l2" else w_gt)[:, None]).sum(0)
                self.counts[gi, pi] += w.sum()
                self.gt_counts[gi, pi] += w_gt.sum()
                if inter is not None:
                    self.int_sums[gi] += (nums["int"] * w_gt[:, None]).sum(0)
                    self.int_counts[gi] += w_gt.sum()
                    self.int_seen[gi] += w.sum()

    def compute(self) -> dict:
        out = {}
        with_int = bool(self.int_seen[0] > 0)
        for gi, group in enumerate(self.groups):
            prefix = "" if group == "all" else f"{group}/"
            for pi, protocol in enumerate(self.protocols):
                key = f"{prefix}{PROTOCOL_KEYS[protocol]}"
                for qi, name in enumerate(_QUANTITIES):
                    count = self.counts[gi, pi] if name == "l2" else self.gt_counts[gi, pi]
                    values = self._values(self.sums[gi, pi, qi], protocol, name, count, self.counts[gi, pi])
                    out.update({f"{key}/{k}": v for k, v in values.items()})
                out[f"{key}/n"] = float(self.counts[gi, pi])
                if protocol == "bevplanner" and with_int:
                    values = self._values(
                        self.int_sums[gi], protocol, "int", self.int_counts[gi], self.int_seen[gi]
                    )
                    out.update({f"{key}/{k}": v for k, v in values.items()})
                    out[f"{key}/n_int"] = float(self.int_counts[gi])
        return out

    def _values(self, sums, protocol: str, name: str, count, samples) -> dict:
        """`finalize` over `count` samples; None values where the group has `samples` but none of them
        the ground truth the quantity needs."""
        if samples > 0 and count == 0:
            return not_available(name)
        return finalize(sums, divisors(protocol, name).to(sums.device), count, name)
