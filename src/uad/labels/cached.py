"""`cached` ROI source: reads the raw detector output that `scripts/pseudo_labels.py` cached.

Boxes come back in pixels of the sample's (resized) image, whatever resolution the detector saw;
filters are applied afterwards by `PretextLabeler` (see `uad.labels.cache` for why).
"""

from __future__ import annotations

from uad.labels.cache import RoiCache


class CachedRois:
    name = "cached"

    def __init__(self, cache_dir: str, version: str | None = None):
        self.cache_dir = str(cache_dir)
        self.version = version
        self._cache: RoiCache | None = None  # opened lazily, in the worker that reads

    def describe(self) -> dict:
        return {"name": self.name, "cache_dir": self.cache_dir, "version": self.cache.version}

    @property
    def cache(self) -> RoiCache:
        if self._cache is None:
            self._cache = RoiCache.open(self.cache_dir, self.version)
        return self._cache

    def __call__(self, sample: dict) -> dict:
        meta = sample["meta"]
        return self.cache.read(str(meta["token"]), meta["image_size"])
