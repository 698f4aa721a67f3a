"""Each rank appends its predictions to its own shard and commits one every `shard_size` samples
(`uad.labels.shards`): a killed job loses at most the uncommitted samples of each rank."""

from __future__ import annotations

import socket
import time

import lightning as L
import torch


class ShardWriter(L.Callback):
    def __init__(self, shard_size: int, split: str, job: str):
        if int(shard_size) < 1:
            raise ValueError(f"shard_size must be >= 1, got {shard_size}")
        self.shard_size, self.split, self.job = int(shard_size), split, job
        self.cache = None  # the RoiCache, set by the job before predicting
        self.buffer: list[dict] = []
        self.stats = {"samples": 0, "images": 0, "rois": 0, "shards": 0}
        self.per_rank: torch.Tensor | None = None  # (world, 6) on every rank after predicting

    def on_predict_start(self, trainer, pl_module) -> None:
        self.rank, self.world, self.start = trainer.global_rank, trainer.world_size, time.perf_counter()

    def on_predict_batch_end(self, trainer, pl_module, outputs, batch, batch_idx, dataloader_idx=0) -> None:
        self.buffer.extend(outputs)
        if len(self.buffer) >= self.shard_size:
            self.flush()

    def flush(self) -> None:
        if not self.buffer:
            return
        name = f"{self.job}-r{self.rank:03d}-{self.stats['shards']:05d}"
        writer = {"job": self.job, "rank": self.rank, "world_size": self.world, "host": socket.gethostname()}
        manifest = self.cache.write_shard(name, self.buffer, split=self.split, writer=writer)
        for key in ("samples", "images", "rois"):
            self.stats[key] += manifest["counts"][key]
        self.stats["shards"] += 1
        self.buffer.clear()

    def on_predict_epoch_end(self, trainer, pl_module) -> None:
        self.flush()

    def on_predict_end(self, trainer, pl_module) -> None:
        s = self.stats
        row = [self.rank, s["samples"], s["images"], s["rois"], s["shards"], time.perf_counter() - self.start]
        gathered = pl_module.all_gather(torch.tensor(row, dtype=torch.float64, device=pl_module.device))
        self.per_rank = gathered.reshape(-1, len(row)).cpu()
