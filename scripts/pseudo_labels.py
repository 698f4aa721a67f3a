"""Run an ROI detector once over a split and cache its raw output (DESIGN.md §1, §5).

    python scripts/pseudo_labels.py data=nuscenes detector=grounding_dino split=train \
        detector.model=/weights/grounding-dino-tiny cache_dir=/data/roi_cache/gdino
    python scripts/pseudo_labels.py ... trainer=ddp trainer.devices=8           # 8 GPUs, one shard per rank
    python scripts/pseudo_labels.py -m hydra/launcher=slurm trainer=ddp trainer.num_nodes=4 ...
    python scripts/pseudo_labels.py merge=[/a/cache,/b/cache] cache_dir=/data/roi_cache/gdino

A Lightning predict job (`uad.pseudo_labels.job`): each rank commits shards of `shard_size` samples;
a rerun skips the samples of committed shards (a damaged or foreign shard is an error naming the
file); `limit=N` processes only the first N samples of the split. It prints samples/s, images/s and
the ETA while it runs and a table per rank at the end. Train with the cache through
`detector=cached detector.cache_dir=...`.
"""

from __future__ import annotations

import hydra
import torch
from omegaconf import DictConfig

from uad.pseudo_labels.job import run


@hydra.main(version_base="1.3", config_path="../conf", config_name="pseudo_labels")
def main(cfg: DictConfig) -> None:
    torch.set_grad_enabled(False)
    run(cfg)


if __name__ == "__main__":
    main()
