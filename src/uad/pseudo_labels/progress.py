"""Progress of the detector pass (samples/s, images/s, ETA) and the summary table at the end.

Lines, not a live bar: they read the same in a terminal and in a SLURM log. Only rank 0 prints; the
job-wide rate is rank 0's rate times the number of ranks (exchanging counts would need a collective
at the same step on every rank), the summary at the end has every rank's exact numbers.
"""

from __future__ import annotations

import sys
import time

import lightning as L
import torch
from rich.console import Console
from rich.table import Table


def duration(seconds: float) -> str:
    seconds = int(round(seconds))
    hours, rest = divmod(seconds, 3600)
    return f"{hours}:{rest // 60:02d}:{rest % 60:02d}"


class Throughput(L.Callback):
    def __init__(self, total: int, every_s: float = 10.0):
        self.total, self.every_s = int(total), float(every_s)

    def on_predict_start(self, trainer, pl_module) -> None:
        self.world, self.done, self.images = trainer.world_size, 0, 0
        self.start = self.last = time.perf_counter()

    def on_predict_batch_end(self, trainer, pl_module, outputs, batch, batch_idx, dataloader_idx=0) -> None:
        self.done += len(outputs)
        self.images += sum(o["num_cams"] for o in outputs)
        now = time.perf_counter()
        if trainer.is_global_zero and (
            now - self.last >= self.every_s or self.done * self.world >= self.total
        ):
            self.last = now
            print(self.line(now - self.start), file=sys.stderr, flush=True)

    def line(self, elapsed: float) -> str:
        done = min(self.done * self.world, self.total)
        rate, image_rate = done / max(elapsed, 1e-9), self.images * self.world / max(elapsed, 1e-9)
        eta = (self.total - done) / rate if rate > 0 else float("inf")
        approx = f" (rank 0 x {self.world})" if self.world > 1 else ""
        return (
            f"pseudo_labels: {done}/{self.total} samples ({100 * done / max(self.total, 1):.0f} %), "
            f"{rate:.2f} samples/s, {image_rate:.1f} images/s{approx}, elapsed {duration(elapsed)}, "
            f"ETA {duration(eta) if eta != float('inf') else '?'}"
        )


def summary_table(per_rank: torch.Tensor | None, stats: dict) -> Table:
    """One row per rank (rank, samples, images, rois, shards, seconds) and the job's total."""
    title = (
        f"ROI cache {stats['cache_dir']} (version {stats['version']}): split {stats['split']} "
        f"{stats['in_cache']}/{stats['split_samples']} samples cached, {stats['skipped']} skipped as done"
    )
    table = Table(title=title)
    for name in ("rank", "samples", "images", "shards", "ROIs / image", "s", "images / s"):
        table.add_column(name, justify="right")
    rows = [] if per_rank is None else per_rank.tolist()
    for rank, samples, images, rois, shards, seconds in rows:
        table.add_row(*_cells(str(int(rank)), samples, images, rois, shards, seconds))
    slowest = max((r[5] for r in rows), default=0.0)  # the ranks run side by side
    t = stats
    table.add_row(*_cells("all", t["samples"], t["images"], t["rois"], t["shards"], slowest), style="bold")
    table.caption = f"wall clock {t['seconds']:.1f} s including start-up; s = each rank's predict loop"
    return table


def _cells(rank, samples, images, rois, shards, seconds) -> list[str]:
    return [
        rank,
        str(int(samples)),
        str(int(images)),
        str(int(shards)),
        f"{rois / max(images, 1):.2f}",
        f"{seconds:.1f}",
        f"{images / max(seconds, 1e-9):.2f}",
    ]


def print_summary(per_rank, stats: dict) -> None:
    Console(width=140).print(summary_table(per_rank, stats))
