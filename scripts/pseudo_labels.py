"""Run an ROI detector once over a split and cache its raw output (DESIGN.md §1, §5).

    python scripts/pseudo_labels.py data=nuscenes detector=grounding_dino split=train \
        detector.model=/weights/grounding-dino-tiny cache_dir=/data/roi_cache/gdino

Resumable: entries already in `cache_dir` are checked (a stale or corrupt one is an error naming the
sample) and skipped; `limit=N` processes only the first N samples of the split. Train with the cache
through `detector=cached detector.cache_dir=...`.
"""

from __future__ import annotations

import time

import hydra
import torch
from hydra.utils import instantiate
from omegaconf import DictConfig
from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn
from rich.table import Table

from uad.labels.cache import RoiCache


def build_dataset(cfg: DictConfig):
    if "dataset" not in cfg.data:
        raise KeyError(f"data config has no 'dataset' node (keys: {list(cfg.data)}); cannot build the split")
    return instantiate(cfg.data.dataset)(split=cfg.split, labeler=None)


def sample_token(dataset, index: int) -> str | None:
    """A sample's token without rendering it, when the dataset can say (else None: build to know)."""
    lookup = getattr(dataset, "sample_token", None)
    return str(lookup(index)) if callable(lookup) else None


def detect(detector, samples: list[dict]) -> list[dict]:
    batched = getattr(detector, "detect_batch", None)
    return batched(samples) if callable(batched) else [detector(s) for s in samples]


def run(cfg: DictConfig) -> dict:
    detector = instantiate(cfg.detector)
    if getattr(detector, "name", None) == "cached" or not callable(getattr(detector, "describe", None)):
        raise ValueError(f"detector {type(detector).__name__} cannot fill an ROI cache; pick a real detector")
    cache = RoiCache.create(cfg.cache_dir, detector.describe())
    dataset = build_dataset(cfg)
    total = len(dataset) if cfg.limit is None else min(int(cfg.limit), len(dataset))
    stats = {"samples": 0, "skipped": 0, "images": 0, "rois": 0}
    pending: list[dict] = []
    start = time.perf_counter()

    def flush():
        for sample, rois in zip(pending, detect(detector, pending)):
            meta = sample["meta"]
            cache.write(meta["token"], rois, meta["image_size"])
            stats["samples"] += 1
            stats["images"] += sample["images"].shape[1]
            stats["rois"] += int(rois["boxes"].shape[0])
        pending.clear()

    columns = (TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn())
    with Progress(*columns, console=Console(stderr=True)) as progress:
        task = progress.add_task(f"{cfg.split}: {type(detector).__name__}", total=total)
        for index in range(total):
            token = sample_token(dataset, index)
            if token is not None and cache.has(token):
                stats["skipped"] += 1
            else:
                sample = dataset[index]
                if cache.has(sample["meta"]["token"]):
                    stats["skipped"] += 1
                else:
                    pending.append(sample)
                    if len(pending) >= int(cfg.batch_size):
                        flush()
            progress.advance(task)
        if pending:
            flush()
    stats["seconds"] = time.perf_counter() - start
    stats["cache_dir"], stats["version"] = str(cache.root), cache.version
    print_summary(stats)
    return stats


def print_summary(stats: dict) -> None:
    images = max(stats["images"], 1)
    table = Table(title=f"ROI cache {stats['cache_dir']} (version {stats['version']})")
    for name in ("samples", "skipped", "images", "ROIs / image", "s / image", "total s"):
        table.add_column(name, justify="right")
    table.add_row(
        str(stats["samples"]),
        str(stats["skipped"]),
        str(stats["images"]),
        f"{stats['rois'] / images:.2f}",
        f"{stats['seconds'] / images:.3f}",
        f"{stats['seconds']:.1f}",
    )
    Console().print(table)


@hydra.main(version_base="1.3", config_path="../conf", config_name="pseudo_labels")
def main(cfg: DictConfig) -> None:
    torch.set_grad_enabled(False)
    run(cfg)


if __name__ == "__main__":
    main()
