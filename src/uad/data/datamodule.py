"""`UADDataModule`: one LightningDataModule for every data source (synthetic town, nuScenes).

`dataset` is a callable (a Hydra `_partial_` of a dataset class) invoked as
`dataset(split=name, labeler=labeler)`; batches are collated with `uad.data.batch.collate` (tensors
stacked, ROIs / GT boxes / meta kept as per-sample lists). Samples are pure functions of their index,
so results do not depend on the number of workers; the worker init only pins each worker to one
thread and seeds its global RNGs from the loader's per-worker seed, for any library that reads them.
`driven_share` gives a train split's aggregation rounds that share of the draws (DAgger's data mix:
a few hundred aggregated samples beside thousands of clean ones would otherwise barely be drawn).
"""

from __future__ import annotations

import random

import lightning as L
import numpy as np
import torch
from torch.utils.data import DataLoader, Sampler

from uad.data.batch import collate


def seed_worker(worker_id: int) -> None:
    """DataLoader worker init: one thread per worker, global RNGs seeded from the worker's torch seed."""
    torch.set_num_threads(1)
    seed = torch.initial_seed() % 2**32
    np.random.seed(seed)  # noqa: NPY002 (seeds the legacy global RNG for libraries that read it)
    random.seed(seed)


class EpochSeededSampler(Sampler[int]):
    """Shuffles with a generator seeded by (seed, epoch), not by the global RNG: a run resumed from a
    checkpoint draws exactly the batches the uninterrupted run would (Lightning calls set_epoch).
    With `weights` [length] an epoch is `length` draws with replacement in those proportions."""

    def __init__(self, length: int, seed: int = 0, weights: torch.Tensor | None = None):
        self.length, self.seed, self.epoch = length, int(seed), 0
        self.weights = weights

    def set_epoch(self, epoch: int) -> None:
        self.epoch = int(epoch)

    def __iter__(self):
        generator = torch.Generator().manual_seed(self.seed * 100_003 + self.epoch)
        if self.weights is not None:
            return iter(torch.multinomial(self.weights, self.length, True, generator=generator).tolist())
        return iter(torch.randperm(self.length, generator=generator).tolist())

    def __len__(self) -> int:
        return self.length


class UADDataModule(L.LightningDataModule):
    def __init__(
        self,
        dataset,
        labeler=None,
        batch_size: int = 4,
        num_workers: int = 2,
        val_batch_size: int | None = None,
        pin_memory: bool = False,
        persistent_workers: bool = True,
        train_split: str = "train",
        val_split: str = "val",
        test_split: str = "test",
        seed: int = 0,
        driven_share: float | None = None,
    ):
        super().__init__()
        if not callable(dataset):
            raise TypeError(
                f"UADDataModule: dataset must be a callable dataset(split=..., labeler=...), got {type(dataset).__name__}"
            )
        if int(batch_size) < 1 or (val_batch_size is not None and int(val_batch_size) < 1):
            raise ValueError(f"UADDataModule: batch sizes must be >= 1, got {batch_size}, {val_batch_size}")
        if int(num_workers) < 0:
            raise ValueError(f"UADDataModule: num_workers must be >= 0, got {num_workers}")
        self.dataset_fn, self.labeler = dataset, labeler
        self.batch_size, self.num_workers = int(batch_size), int(num_workers)
        self.val_batch_size = int(val_batch_size) if val_batch_size is not None else self.batch_size
        self.pin_memory, self.persistent_workers = bool(pin_memory), bool(persistent_workers)
        self.splits = {"train": train_split, "val": val_split, "test": test_split}
        self.datasets: dict = {}
        self.seed = int(seed)
        if driven_share is not None and not 0.0 < float(driven_share) < 1.0:
            raise ValueError(f"UADDataModule: driven_share must be in (0, 1) or null, got {driven_share}")
        self.driven_share = driven_share

    def dataset(self, role: str):
        """The dataset for a role ('train', 'val', 'test'), built on first use."""
        if role not in self.datasets:
            self.datasets[role] = self.dataset_fn(split=self.splits[role], labeler=self.labeler)
        return self.datasets[role]

    def setup(self, stage: str | None = None) -> None:
        roles = {"fit": ("train", "val"), "validate": ("val",), "test": ("test",), "predict": ("test",)}
        for role in roles.get(stage, ("train", "val", "test")):
            self.dataset(role)

    def train_weights(self, dataset) -> torch.Tensor | None:
        """Per-sample draw weights giving the train split's aggregation rounds `driven_share` of the
        draws (the rest spread evenly over the clean and recovery samples); None for uniform draws."""
        if self.driven_share is None:
            return None
        rounds = getattr(dataset, "sample_kinds", lambda: None)()
        if rounds is None or not (rounds == "aggregation").any() or (rounds == "aggregation").all():
            return None
        driven = torch.from_numpy(rounds == "aggregation")
        share = float(self.driven_share)
        return torch.where(driven, share / driven.sum(), (1.0 - share) / (~driven).sum()).double()

    def _loader(self, role: str, shuffle: bool, batch_size: int) -> DataLoader:
        workers = self.num_workers
        dataset = self.dataset(role)
        weights = self.train_weights(dataset) if shuffle else None
        return DataLoader(
            dataset,
            batch_size=batch_size,
            sampler=EpochSeededSampler(len(dataset), self.seed, weights) if shuffle else None,
            num_workers=workers,
            collate_fn=collate,
            pin_memory=self.pin_memory,
            persistent_workers=self.persistent_workers and workers > 0,
            worker_init_fn=seed_worker if workers > 0 else None,
            drop_last=False,
        )

    def train_dataloader(self) -> DataLoader:
        return self._loader("train", True, self.batch_size)

    def val_dataloader(self) -> DataLoader:
        return self._loader("val", False, self.val_batch_size)

    def test_dataloader(self) -> DataLoader:
        return self._loader("test", False, self.val_batch_size)

    def predict_dataloader(self) -> DataLoader:
        return self._loader("test", False, self.val_batch_size)
