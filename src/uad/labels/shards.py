"""One shard of the ROI cache: the raw ROIs of a run of samples in one tensor file plus a JSON manifest.

Why shards: a detector pass over a fleet log is hundreds of thousands of samples; one file per sample
is slow on cluster file systems and cannot say which job wrote what. Each rank of a pseudo-labelling
job appends samples to its own shard and commits it every `shard_size` samples:

- `<name>.pt`: `tokens` (list of S str), `image_size` long [S, 2] (H, W the detector saw),
  `offsets` long [S + 1] (the ROIs of sample i are rows offsets[i]:offsets[i+1]), and the ROI columns
  `boxes` float [R, 4] (normalised x0 y0 x1 y1), `cam` long [R], `score` float [R], `label` long [R].
- `<name>.json`: the manifest (format, version, detector, split, the sample tokens, counts, the
  tensor file's byte size and sha256, who wrote it). It is written *after* the tensor file, both via
  a temporary file and os.replace: a shard exists once its manifest does, so a killed job leaves
  only whole shards (and at most one orphan tensor file, which nothing reads).

Every check names the shard file and what is wrong (`RoiCacheError`).
"""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

import torch

SHARD_FORMAT = 2
FIELDS = {
    "boxes": (torch.float32, (4,)),
    "cam": (torch.long, ()),
    "score": (torch.float32, ()),
    "label": (torch.long, ()),
}


class RoiCacheError(RuntimeError):
    """A missing, stale or corrupt ROI cache, shard or entry; the message names the file."""


def atomic_write(path: Path, write) -> None:
    """`write(tmp_path)`, then move it over `path`: readers see the old file or the whole new one."""
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    write(tmp)
    os.replace(tmp, path)


def sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def write_shard(directory: Path, name: str, entries: list[dict], header: dict) -> dict:
    """Commit the entries (token, image_size, normalised ROI columns) as shard `name`; the manifest."""
    if (directory / f"{name}.json").exists():
        raise RoiCacheError(
            f"ROI cache shard {directory / name}.json exists already; shards are never rewritten"
        )
    counts = [int(e["boxes"].shape[0]) for e in entries]
    data = {
        "format": SHARD_FORMAT,
        "version": header["version"],
        "tokens": [str(e["token"]) for e in entries],
        "image_size": torch.tensor([list(e["image_size"]) for e in entries], dtype=torch.long).reshape(-1, 2),
        "offsets": torch.tensor([0, *counts]).cumsum(0),
        **{
            k: torch.cat([e[k].reshape(-1, *shape) for e in entries]).to(dt)
            for k, (dt, shape) in FIELDS.items()
        },
    }
    tensor_path = directory / f"{name}.pt"
    atomic_write(tensor_path, lambda tmp: torch.save(data, tmp))
    manifest = {
        **header,
        "format": SHARD_FORMAT,
        "file": tensor_path.name,
        "bytes": tensor_path.stat().st_size,
        "sha256": sha256(tensor_path),
        "counts": {
            "samples": len(entries),
            "images": sum(int(e["num_cams"]) for e in entries),
            "rois": sum(counts),
        },
        "samples": data["tokens"],
    }
    text = json.dumps(manifest, indent=1, sort_keys=True, default=str)
    atomic_write(directory / f"{name}.json", lambda tmp: tmp.write_text(text))
    return manifest


def read_manifest(path: Path, version: str) -> dict:
    """A shard manifest, checked against the cache `version` and against its tensor file's size."""
    try:
        manifest = json.loads(path.read_text())
        tokens, expected = manifest["samples"], manifest["bytes"]
        found, fmt = manifest["version"], manifest["format"]
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise RoiCacheError(f"corrupt ROI cache shard manifest {path}: {type(err).__name__}: {err}") from err
    if fmt != SHARD_FORMAT or found != version:
        raise RoiCacheError(
            f"foreign ROI cache shard {path}: format {fmt}, version {found} "
            f"(detector {manifest.get('detector')}); this cache is format {SHARD_FORMAT}, version {version}. "
            f"It was written by another detector or config: move it to the cache it belongs to"
        )
    if not isinstance(tokens, list) or len(set(tokens)) != len(tokens):
        raise RoiCacheError(
            f"corrupt ROI cache shard manifest {path}: 'samples' is not a list of unique tokens"
        )
    tensor_path = path.with_name(str(manifest.get("file", "")))
    if not tensor_path.is_file():
        raise RoiCacheError(f"ROI cache shard {path} names tensor file {tensor_path.name}, which is missing")
    size = tensor_path.stat().st_size
    if size != expected:
        raise RoiCacheError(
            f"truncated or overwritten ROI cache shard {tensor_path}: {size} bytes, its manifest "
            f"{path.name} says {expected}; delete both files and re-run scripts/pseudo_labels.py to redo them"
        )
    return manifest


def load_shard(manifest_path: Path, manifest: dict) -> dict:
    """The tensors of a shard, checked against its manifest (checksum, tokens, field layout)."""
    path = manifest_path.with_name(manifest["file"])
    if sha256(path) != manifest["sha256"]:
        raise RoiCacheError(f"corrupt ROI cache shard {path}: its sha256 differs from {manifest_path.name}")
    try:
        data = torch.load(path, map_location="cpu", weights_only=True, mmap=True)
    except Exception as err:  # any unpickling failure means the file is damaged
        raise RoiCacheError(f"corrupt ROI cache shard {path}: {err}") from err
    problem = check_shard(data, manifest)
    if problem:
        raise RoiCacheError(f"corrupt ROI cache shard {path}: {problem}")
    return data


def check_shard(data, manifest: dict) -> str | None:
    if not isinstance(data, dict):
        return f"expected a dict, got {type(data).__name__}"
    missing = [k for k in ("version", "tokens", "offsets", "image_size", *FIELDS) if k not in data]
    if missing:
        return f"missing fields {missing}"
    if data["tokens"] != manifest["samples"]:
        return f"its samples differ from those of its manifest ({len(data['tokens'])} vs {len(manifest['samples'])})"
    rows = int(data["offsets"][-1]) if len(data["offsets"]) == len(data["tokens"]) + 1 else -1
    for name, (dtype, trailing) in FIELDS.items():
        value = data[name]
        if not isinstance(value, torch.Tensor) or value.dtype != dtype or tuple(value.shape[1:]) != trailing:
            return f"field {name!r} is not {dtype} [R, *{trailing}]"
        if value.shape[0] != rows:
            return f"field {name!r} has {value.shape[0]} rows, offsets say {rows}"
    return None
