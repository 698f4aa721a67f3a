"""`python scripts/pseudo_labels.py ...`: one detector pass over a split into the sharded ROI cache.

Linear: detector, trainer (any `trainer=` config: cpu, gpu, ddp on N devices and nodes, ddp_sim),
cache, pending samples, `trainer.predict`, summary. Resumable: the samples of committed shards are
skipped, so a killed job rerun with the same command ends with the cache an uninterrupted run writes.
With `merge=[dir, ...]` it checks the shards of other caches (other jobs, other clusters, format-1
caches) and copies them into `cache_dir` instead.
"""

from __future__ import annotations

import os
import secrets
import time

import torch
from hydra.utils import instantiate
from lightning.pytorch.utilities import rank_zero_info
from omegaconf import DictConfig
from rich.console import Console
from rich.table import Table

from uad import ddp_hydra
from uad.labels.cache import RoiCache, merge_caches
from uad.pseudo_labels.data import PendingSamples, collate, digest, pending_indices
from uad.pseudo_labels.predictor import RoiPredictor
from uad.pseudo_labels.progress import Throughput, print_summary
from uad.pseudo_labels.writer import ShardWriter

JOB_ENV = "UAD_PSEUDO_LABELS_JOB"


def build_dataset(cfg: DictConfig):
    if "dataset" not in cfg.data:
        raise KeyError(f"data config has no 'dataset' node (keys: {list(cfg.data)}); cannot build the split")
    return instantiate(cfg.data.dataset)(split=cfg.split, labeler=None)


def run(cfg: DictConfig) -> dict:
    if cfg.get("merge"):
        return merge(cfg)
    if str(cfg.trainer.precision) not in ("32", "32-true"):
        raise ValueError(
            f"pseudo_labels: trainer.precision={cfg.trainer.precision}; set detector.dtype instead "
            f"(bfloat16 | float16 | auto): the dtype is part of the cache version"
        )
    ddp_hydra.install()
    ddp_env = ddp_hydra.ddp_env_snapshot()
    detector = instantiate(cfg.detector)
    if getattr(detector, "name", None) == "cached" or not callable(getattr(detector, "detect_images", None)):
        raise ValueError(
            f"detector {getattr(detector, 'name', type(detector).__name__)} has no batched detect_images: "
            f"it runs online, per sample (gt2d, simulated are cheap); the ROI cache is for grounding_dino"
        )
    # one job name for all ranks (children inherit the environment); with the rank and a counter it
    # makes shard names that never collide, also across jobs writing into one cache
    own_job = JOB_ENV not in os.environ
    job = os.environ.setdefault(JOB_ENV, f"{time.strftime('%Y%m%d-%H%M%S')}-{secrets.token_hex(3)}")
    try:
        writer = ShardWriter(cfg.shard_size, cfg.split, job)
        dataset = build_dataset(cfg)
        trainer = instantiate(cfg.trainer, callbacks=[writer])
        detector.device_name = trainer.strategy.root_device.type  # the dtype `auto` resolves for it
        cache = writer.cache = RoiCache.create(cfg.cache_dir, detector.describe())
        todo, tokens = pending_indices(dataset, cache, cfg.split, cfg.limit, cfg.part, cfg.parts)
        end = len(tokens) if cfg.limit is None else min(int(cfg.limit), len(tokens))
        share = len(range(int(cfg.part), end, int(cfg.parts)))  # this job's samples
        stats = {"split": cfg.split, "skipped": share - len(todo), "split_samples": len(tokens)}
        per_rank, start = None, time.perf_counter()
        if todo:
            trainer.callbacks.append(Throughput(len(todo), cfg.progress_every_s))
            loader = torch.utils.data.DataLoader(
                PendingSamples(dataset, todo),
                batch_size=int(cfg.batch_size),
                num_workers=int(cfg.num_workers),
                collate_fn=collate,
                pin_memory=trainer.strategy.root_device.type == "cuda",
            )
            rank_zero_info(f"pseudo_labels: {len(todo)} samples to do, {stats['skipped']} already cached")
            trainer.predict(
                RoiPredictor(detector, digest(todo)), dataloaders=loader, return_predictions=False
            )
            per_rank = writer.per_rank
        totals = per_rank.sum(0).tolist() if per_rank is not None else [0] * 6
        stats.update(dict(zip(("samples", "images", "rois", "shards"), map(int, totals[1:5]))))
        stats["seconds"] = time.perf_counter() - start
        cache.refresh()
        stats.update(cache_dir=str(cache.root), version=cache.version, in_cache=sum(map(cache.has, tokens)))
        if trainer.is_global_zero:
            print_summary(per_rank, stats)
        return stats
    finally:
        ddp_hydra.end_job(ddp_env)
        if own_job:
            os.environ.pop(JOB_ENV, None)


def merge(cfg: DictConfig) -> dict:
    sources = [str(s) for s in cfg.merge]
    out = merge_caches(sources, cfg.cache_dir, int(cfg.shard_size))
    samples = sum(m["counts"]["samples"] for m in out.shards.values())
    rois = sum(m["counts"]["rois"] for m in out.shards.values())
    images = sum(m["counts"]["images"] for m in out.shards.values())
    table = Table(title=f"merged {len(sources)} ROI caches into {out.root} (version {out.version})")
    for name in ("shards", "samples", "images", "ROIs / image"):
        table.add_column(name, justify="right")
    table.add_row(str(len(out.shards)), str(samples), str(images), f"{rois / max(images, 1):.2f}")
    Console(width=140).print(table)
    return {"cache_dir": str(out.root), "version": out.version, "shards": len(out.shards), "samples": samples}
