"""Optional on-disk cache of rendered samples (before labels), one file per sample, written atomically.

Images are kept as the 8-bit RGB the renderer quantises to and boolean rasters are bit-packed, so a
cached sample is about 0.5 MB at the default size and loads to exactly the tensors it was built from.
The file name carries every option that changes the content, plus a format version.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import torch

VERSION = 1
PACKED = ("occupancy", "drivable_boundary")


def _pack(t: torch.Tensor) -> dict:
    return {"shape": list(t.shape), "bits": torch.from_numpy(np.packbits(t.numpy().ravel()))}


def _unpack(d: dict) -> torch.Tensor:
    n = int(np.prod(d["shape"]))
    return torch.from_numpy(np.unpackbits(d["bits"].numpy())[:n].astype(bool).reshape(d["shape"]))


class SampleCache:
    def __init__(self, root: str | os.PathLike, tag: str):
        self.root = Path(root)
        self.tag = f"{tag}-v{VERSION}"

    def path(self, token: str) -> Path:
        return self.root / self.tag / f"{token}.pt"

    def load(self, token: str) -> dict | None:
        path = self.path(token)
        if not path.exists():
            return None
        try:
            data = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as err:  # a torn or foreign file: name it rather than train on garbage
            raise RuntimeError(
                f"synthetic sample cache: cannot read {path} ({err}); delete it to rebuild"
            ) from err
        for key in PACKED:
            if key in data:
                data[key] = _unpack(data[key])
        return data

    def save(self, token: str, sample: dict) -> None:
        path = self.path(token)
        path.parent.mkdir(parents=True, exist_ok=True)
        data = dict(sample)
        for key in PACKED:
            if key in sample:
                data[key] = _pack(sample[key])
        tmp = path.with_suffix(f".tmp{os.getpid()}")
        torch.save(data, tmp)
        os.replace(tmp, path)
