"""Trunk features kept per image, for a frozen trunk: the same numbers for less CPU.

With every trunk stage frozen (`frozen_stages` covering all feature levels) and BatchNorm in eval mode,
the trunk is a fixed function of its input image, and over a fit of several epochs the same images
come back again and again (a sample's history frame is its predecessor's current frame, too). The
cache keys each image by a hash of its bytes, computes the trunk only for images it has not seen (in
one batch), and keeps at most `capacity` images' features (least recently used dropped first). The
FPN neck after the trunk still trains. Nothing else changes: a fit with and without the cache
computes the same trunk outputs.
"""

from __future__ import annotations

import hashlib
from collections import OrderedDict

import torch


class TrunkCache:
    def __init__(self, capacity: int):
        self.capacity = int(capacity)
        self.store: OrderedDict = OrderedDict()  # key -> tuple of per-level tensors [C_l, h_l, w_l]
        self.hits = self.misses = 0

    @staticmethod
    def key(image: torch.Tensor) -> bytes:
        return hashlib.sha1(image.detach().contiguous().cpu().numpy().tobytes()).digest()

    def __call__(self, trunk, images: torch.Tensor) -> list[torch.Tensor]:
        """images [B', 3, H, W] -> the trunk's levels [B', C_l, h_l, w_l], computed for unseen images only."""
        keys = [self.key(im) for im in images]
        missing = [i for i, k in enumerate(keys) if k not in self.store]
        if missing:
            with torch.no_grad():
                fresh = trunk(images[missing])
            for n, i in enumerate(missing):
                self.store[keys[i]] = tuple(level[n].clone() for level in fresh)
        self.misses += len(missing)
        self.hits += len(keys) - len(missing)
        for k in keys:
            self.store.move_to_end(k)
        levels = [torch.stack(parts) for parts in zip(*(self.store[k] for k in keys))]
        while len(self.store) > self.capacity:
            self.store.popitem(last=False)
        return levels
