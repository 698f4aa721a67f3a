"""Angular-objectness metrics: AP, AUROC, PR and ROC curves of P_a against Y_obj, overall and per command.

Every sector of every sample is one binary decision (probability P_a[k] vs label Y_obj[k]). The
torchmetrics states reduce across DDP ranks: with `thresholds=None` (exact) the predictions are
gathered (`cat` states), with an int the states are per-threshold confusion counts (summed, bounded
memory, AP/AUROC then approximate to the threshold grid).
"""

from __future__ import annotations

import torch
from torch import nn
from torchmetrics import Metric
from torchmetrics.classification import (
    BinaryAUROC,
    BinaryAveragePrecision,
    BinaryPrecisionRecallCurve,
    BinaryROC,
)

from uad.geometry.driving import COMMAND_NAMES


class ObjectnessMetrics(Metric):
    """`update(probs [B, K], target [B, K], command [B])`; `compute()` -> {"objectness/ap", ...}.

    Keys: objectness/ap, objectness/auroc, objectness/n (sectors), and "{command}/objectness/..." per
    command. `curves()` gives the PR and ROC curves per group for `plot_objectness_curves`.
    """

    full_state_update = False

    def __init__(self, by_command: bool = True, thresholds: int | None = None, **kwargs):
        super().__init__(**kwargs)
        self.groups = ("all", *COMMAND_NAMES) if by_command else ("all",)
        self.ap = nn.ModuleList([BinaryAveragePrecision(thresholds=thresholds) for _ in self.groups])
        self.auroc = nn.ModuleList([BinaryAUROC(thresholds=thresholds) for _ in self.groups])
        self.pr = nn.ModuleList([BinaryPrecisionRecallCurve(thresholds=thresholds) for _ in self.groups])
        self.roc = nn.ModuleList([BinaryROC(thresholds=thresholds) for _ in self.groups])
        self.add_state("counts", torch.zeros(len(self.groups), 2, dtype=torch.float64), dist_reduce_fx="sum")

    def update(self, probs: torch.Tensor, target: torch.Tensor, command: torch.Tensor) -> None:
        if probs.shape != target.shape or probs.dim() != 2 or command.shape != probs.shape[:1]:
            raise ValueError(
                f"ObjectnessMetrics.update: probs {tuple(probs.shape)} and target {tuple(target.shape)} "
                f"must both be [B, K] and command {tuple(command.shape)} [B]"
            )
        if probs.numel() and (probs.min() < 0 or probs.max() > 1):
            raise ValueError(
                "ObjectnessMetrics.update: probs must be probabilities in [0, 1] (apply sigmoid)"
            )
        probs, target = probs.detach().float(), target.long()
        for gi, group in enumerate(self.groups):
            keep = (
                torch.ones_like(command, dtype=torch.bool)
                if gi == 0
                else command == COMMAND_NAMES.index(group)
            )
            p, y = probs[keep].flatten(), target[keep].flatten()
            for metric in (self.ap[gi], self.auroc[gi], self.pr[gi], self.roc[gi]):
                metric.update(p, y)
            self.counts[gi, 0] += y.numel()
            self.counts[gi, 1] += y.sum()

    def compute(self) -> dict:
        out = {}
        for gi, group in enumerate(self.groups):
            key = "objectness" if group == "all" else f"{group}/objectness"
            n, positives = self.counts[gi].tolist()
            defined = 0 < positives < n  # AP and AUROC need both classes
            out[f"{key}/ap"] = float(self.ap[gi].compute()) if defined else float("nan")
            out[f"{key}/auroc"] = float(self.auroc[gi].compute()) if defined else float("nan")
            out[f"{key}/n"] = n
            out[f"{key}/positive_rate"] = positives / n if n else float("nan")
        return out

    def curves(self) -> dict:
        """{group: {"pr": (precision, recall, thresholds), "roc": (fpr, tpr, thresholds)}} (CPU tensors)."""
        out = {}
        for gi, group in enumerate(self.groups):
            n, positives = self.counts[gi].tolist()
            if 0 < positives < n:
                pr = tuple(t.cpu() for t in self.pr[gi].compute())
                roc = tuple(t.cpu() for t in self.roc[gi].compute())
                out[group] = {"pr": pr, "roc": roc}
        return out

    def reset(self) -> None:
        super().reset()
        for metrics in (self.ap, self.auroc, self.pr, self.roc):
            for metric in metrics:
                metric.reset()


def plot_objectness_curves(curves: dict, path, scores: dict | None = None) -> None:
    """Draw the PR and ROC curves of `ObjectnessMetrics.curves()` side by side into a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    scores = scores or {}
    fig, (ax_pr, ax_roc) = plt.subplots(1, 2, figsize=(10, 4.5))
    for group, c in curves.items():
        key = "objectness" if group == "all" else f"{group}/objectness"
        precision, recall, _ = c["pr"]
        fpr, tpr, _ = c["roc"]
        ap, auroc = scores.get(f"{key}/ap"), scores.get(f"{key}/auroc")
        ax_pr.plot(
            recall.numpy(), precision.numpy(), label=group + (f" (AP {ap:.3f})" if ap is not None else "")
        )
        ax_roc.plot(
            fpr.numpy(), tpr.numpy(), label=group + (f" (AUROC {auroc:.3f})" if auroc is not None else "")
        )
    ax_roc.plot([0, 1], [0, 1], color="grey", linestyle=":", linewidth=1)
    for ax, (xl, yl, title) in zip(
        (ax_pr, ax_roc),
        (("recall", "precision", "Precision-recall"), ("false-positive rate", "true-positive rate", "ROC")),
    ):
        ax.set(xlabel=xl, ylabel=yl, title=f"Angular objectness: {title}", xlim=(0, 1), ylim=(0, 1.02))
        ax.grid(alpha=0.3)
        ax.legend(loc="lower left" if ax is ax_pr else "lower right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
