"""On-disk ROI cache written by `scripts/pseudo_labels.py` and read by the `cached` ROI source.

Decisions (DESIGN.md §5):
- What is stored is the detector's *raw* output (every box above the detector's own score floor, with
  its score and group label), not the filtered ROIs. The confidence threshold, prompt selection and
  rule filter are applied when the cache is read (by `PretextLabeler`), so the threshold / prompt /
  rule-filter ablations all reuse one detector pass. The version is therefore a hash of the detector
  name and its full config (`describe()`: weights, prompt words, score floor, ...) plus the cache
  format; the filters are not part of it because they cannot make an entry stale.
- Boxes are stored normalised to [0, 1] of the image width / height the detector saw, so a cache made
  from full-resolution images serves any training resolution.
- Layout: `<root>/manifest.json` (format, version, detector description) and one file per sample,
  `<root>/entries/<token>.pt`, holding all cameras of that sample (the `cam` column keys the camera).
  Each entry is written to a temporary file and moved into place with os.replace, so an interrupted
  run leaves only complete entries and a re-run skips them.
- A stale entry (another version) or a corrupt one (unreadable, wrong token, bad fields) raises
  `RoiCacheError` naming the sample token and the file.
"""

from __future__ import annotations

import hashlib
import json
import os
import re
from pathlib import Path

import torch

CACHE_FORMAT = 1
FIELDS = {
    "boxes": (torch.float32, (4,)),
    "cam": (torch.long, ()),
    "score": (torch.float32, ()),
    "label": (torch.long, ()),
}


class RoiCacheError(RuntimeError):
    """A missing, stale or corrupt ROI cache (or entry); the message names the sample and the path."""


def cache_version(description: dict) -> str:
    """Version hash of a detector description (name + config) and the cache format."""
    blob = json.dumps({"format": CACHE_FORMAT, "detector": description}, sort_keys=True, default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


def entry_name(token: str) -> str:
    """File name of a sample token: the token itself when file-safe, else a sanitised form + hash."""
    token = str(token)
    if re.fullmatch(r"[A-Za-z0-9_.-]{1,120}", token) and not token.startswith("."):
        return f"{token}.pt"
    safe = re.sub(r"[^A-Za-z0-9_.-]", "_", token)[:80].lstrip(".")
    return f"{safe}-{hashlib.sha1(token.encode()).hexdigest()[:12]}.pt"


def atomic_save(obj, path: Path) -> None:
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    torch.save(obj, tmp)
    os.replace(tmp, path)


class RoiCache:
    """One cache directory with a fixed version; use `create` to write, `open` to read."""

    def __init__(self, root, version: str, description: dict | None = None):
        self.root = Path(root)
        self.version = version
        self.description = description or {}

    @property
    def manifest_path(self) -> Path:
        return self.root / "manifest.json"

    @classmethod
    def create(cls, root, description: dict) -> RoiCache:
        """Open `root` for writing `description`'s detector; refuse a cache made by another config."""
        version = cache_version(description)
        cache = cls(root, version, description)
        if cache.manifest_path.exists():
            existing = cls.open(root)
            if existing.version != version:
                raise RoiCacheError(
                    f"ROI cache {cache.root} holds version {existing.version} "
                    f"({existing.description}); this detector config is version {version} "
                    f"({description}). Use another cache_dir or delete the old cache."
                )
            return existing
        (cache.root / "entries").mkdir(parents=True, exist_ok=True)
        manifest = {"format": CACHE_FORMAT, "version": version, "detector": description}
        tmp = cache.manifest_path.with_name(f".manifest.json.tmp{os.getpid()}")
        tmp.write_text(json.dumps(manifest, indent=2, sort_keys=True, default=str))
        os.replace(tmp, cache.manifest_path)
        return cache

    @classmethod
    def open(cls, root, version: str | None = None) -> RoiCache:
        """Open an existing cache; with `version`, a cache of another version is stale (an error)."""
        path = Path(root) / "manifest.json"
        if not path.exists():
            raise RoiCacheError(
                f"no ROI cache at {Path(root)} (missing {path.name}); write one with "
                f"`python scripts/pseudo_labels.py cache_dir={root} ...`"
            )
        try:
            manifest = json.loads(path.read_text())
            found = manifest["version"]
        except (ValueError, KeyError) as err:
            raise RoiCacheError(f"corrupt ROI cache manifest {path}: {err}") from err
        if version is not None and found != version:
            raise RoiCacheError(
                f"stale ROI cache {Path(root)}: it holds version {found}, expected {version}; "
                f"re-run scripts/pseudo_labels.py into a new cache_dir"
            )
        return cls(root, found, manifest.get("detector"))

    def entry_path(self, token: str) -> Path:
        return self.root / "entries" / entry_name(token)

    def has(self, token: str) -> bool:
        """Whether a complete entry exists; an existing stale or corrupt one raises."""
        if not self.entry_path(token).exists():
            return False
        self.read_normalized(token)
        return True

    def write(self, token: str, rois: dict, image_size) -> Path:
        """Store raw ROIs in pixels of an image of `image_size` (H, W), normalised to [0, 1]."""
        height, width = (float(s) for s in image_size)
        scale = torch.tensor([width, height, width, height])
        entry = {
            "format": CACHE_FORMAT,
            "version": self.version,
            "token": str(token),
            "image_size": [int(height), int(width)],
            "boxes": (rois["boxes"].detach().cpu().float().reshape(-1, 4) / scale),
            "cam": rois["cam"].detach().cpu().long(),
            "score": rois["score"].detach().cpu().float(),
            "label": rois["label"].detach().cpu().long(),
        }
        path = self.entry_path(token)
        atomic_save(entry, path)
        return path

    def read_normalized(self, token: str) -> dict:
        path = self.entry_path(token)
        if not path.exists():
            raise RoiCacheError(
                f"ROI cache {self.root} has no entry for sample {token!r} ({path.name}); "
                f"run scripts/pseudo_labels.py over this split first"
            )
        try:
            entry = torch.load(path, map_location="cpu", weights_only=True)
        except Exception as err:  # any unpickling failure means the file is damaged
            raise RoiCacheError(f"corrupt ROI cache entry for sample {token!r} at {path}: {err}") from err
        problem = check_entry(entry, token)
        if problem:
            raise RoiCacheError(f"corrupt ROI cache entry for sample {token!r} at {path}: {problem}")
        if entry["version"] != self.version:
            raise RoiCacheError(
                f"stale ROI cache entry for sample {token!r} at {path}: version {entry['version']} "
                f"!= cache version {self.version}; re-run scripts/pseudo_labels.py into a fresh cache_dir"
            )
        return {k: entry[k] for k in FIELDS}

    def read(self, token: str, image_size) -> dict:
        """ROIs of a sample in pixels of an image of `image_size` (H, W)."""
        rois = self.read_normalized(token)
        height, width = (float(s) for s in image_size)
        rois["boxes"] = rois["boxes"] * torch.tensor([width, height, width, height])
        return rois


def check_entry(entry, token: str) -> str | None:
    if not isinstance(entry, dict):
        return f"expected a dict, got {type(entry).__name__}"
    missing = [k for k in ("version", "token", *FIELDS) if k not in entry]
    if missing:
        return f"missing fields {missing}"
    if entry["token"] != str(token):
        return f"it belongs to sample {entry['token']!r}"
    count = None
    for name, (dtype, trailing) in FIELDS.items():
        value = entry[name]
        if not isinstance(value, torch.Tensor) or value.dtype != dtype or tuple(value.shape[1:]) != trailing:
            return f"field {name!r} is not {dtype} [M, *{trailing}]"
        count = value.shape[0] if count is None else count
        if value.shape[0] != count:
            return f"field {name!r} has {value.shape[0]} rows, others {count}"
    return None
