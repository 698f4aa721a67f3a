"""On-disk ROI cache written by `scripts/pseudo_labels.py` and read by the `cached` ROI source.

Decisions (DESIGN.md §5):
- What is stored is the detector's *raw* output (every box above the detector's own score floor, with
  its score and group label), not the filtered ROIs. The confidence threshold, prompt selection and
  rule filter are applied when the cache is read (by `PretextLabeler`), so the threshold / prompt /
  rule-filter ablations all reuse one detector pass. The version is therefore a hash of the detector
  name and its full config (`describe()`: weights, prompt words, score floor, dtype, ...) plus the
  cache format; the filters are not part of it because they cannot make an entry stale.
- Boxes are stored normalised to [0, 1] of the image width / height the detector saw, so a cache made
  from full-resolution images serves any training resolution.
- Layout (format 2): `<root>/manifest.json` (format, version, detector description) and
  `<root>/shards/<name>.{pt,json}`, the shards that the ranks of one or several jobs committed
  (`uad.labels.shards`). A cache is the union of its shards: merging caches is moving shards into one
  `shards/` folder (`merge_caches` checks them on the way). A sample in two shards, a shard of another
  version, a truncated or damaged shard are errors naming the shard file.
- Format 1 (one `entries/<token>.pt` per sample) is refused with the command that converts it.
"""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path

import torch

from uad.labels.shards import FIELDS, RoiCacheError, atomic_write, load_shard, read_manifest, write_shard

__all__ = ["CACHE_FORMAT", "RoiCache", "RoiCacheError", "cache_version", "merge_caches"]

CACHE_FORMAT = 2


def cache_version(description: dict) -> str:
    """Version hash of a detector description (name + config) and the cache format."""
    blob = json.dumps({"format": CACHE_FORMAT, "detector": description}, sort_keys=True, default=str)
    return hashlib.sha1(blob.encode()).hexdigest()[:16]


class RoiCache:
    """One cache directory with a fixed version; use `create` to write, `open` to read."""

    def __init__(self, root, version: str, description: dict | None = None):
        self.root = Path(root)
        self.version = version
        self.description = description or {}
        self._index: dict[str, tuple[Path, int]] | None = None  # token -> (shard manifest, position)
        self.shards: dict[Path, dict] = {}  # manifest path -> manifest
        self._loaded: dict[Path, dict] = {}  # manifest path -> tensors (memory-mapped)

    @property
    def manifest_path(self) -> Path:
        return self.root / "manifest.json"

    @property
    def shard_dir(self) -> Path:
        return self.root / "shards"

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
        cache.shard_dir.mkdir(parents=True, exist_ok=True)
        manifest = {"format": CACHE_FORMAT, "version": version, "detector": description}
        text = json.dumps(manifest, indent=2, sort_keys=True, default=str)
        atomic_write(cache.manifest_path, lambda tmp: tmp.write_text(text))
        return cache

    @classmethod
    def open(cls, root, version: str | None = None) -> RoiCache:
        """Open an existing cache; with `version`, a cache of another version is stale (an error)."""
        manifest = read_cache_manifest(Path(root))
        if manifest.get("format") != CACHE_FORMAT:
            raise RoiCacheError(
                f"ROI cache {Path(root)} is format {manifest.get('format')} (one file per sample); this "
                f"code reads format {CACHE_FORMAT} (shards). Convert it once with `python "
                f"scripts/pseudo_labels.py merge=[{root}] cache_dir=<new dir>` or re-run the detector"
            )
        found = manifest["version"]
        if version is not None and found != version:
            raise RoiCacheError(
                f"stale ROI cache {Path(root)}: it holds version {found}, expected {version}; "
                f"re-run scripts/pseudo_labels.py into a new cache_dir"
            )
        return cls(root, found, manifest.get("detector"))

    @property
    def index(self) -> dict[str, tuple[Path, int]]:
        if self._index is None:
            self.refresh()
        return self._index

    def refresh(self) -> None:
        """Re-read every shard manifest (each checked: version, size, no sample in two shards)."""
        index, shards = {}, {}
        for path in sorted(self.shard_dir.glob("*.json")):
            manifest = read_manifest(path, self.version)
            for position, token in enumerate(manifest["samples"]):
                if token in index:
                    raise RoiCacheError(
                        f"ROI cache shard {path} holds sample {token!r}, which shard "
                        f"{index[token][0].name} holds too; delete one of the two shards (.json and .pt)"
                    )
                index[token] = (path, position)
            shards[path] = manifest
        self._index, self.shards = index, shards

    def has(self, token: str) -> bool:
        return str(token) in self.index

    def verify(self) -> None:
        """Check every shard's checksum and layout (what a resumed job trusts without reading it)."""
        if self._index is None:
            self.refresh()
        for path, manifest in self.shards.items():
            load_shard(path, manifest)

    def write_shard(self, name: str, entries: list[dict], **header) -> dict:
        """Commit entries (token, image_size, num_cams, normalised ROI columns) as shard `name`."""
        header = {"version": self.version, "detector": self.description, **header}
        return write_shard(self.shard_dir, name, entries, header)

    def shard(self, manifest_path: Path) -> dict:
        if manifest_path not in self._loaded:
            self._loaded[manifest_path] = load_shard(manifest_path, self.shards[manifest_path])
        return self._loaded[manifest_path]

    def read_normalized(self, token: str) -> dict:
        token = str(token)
        if token not in self.index:
            raise RoiCacheError(
                f"ROI cache {self.root} has no entry for sample {token!r} (in none of its "
                f"{len(self.shards)} shards); run scripts/pseudo_labels.py over this split first"
            )
        path, position = self.index[token]
        try:
            data = self.shard(path)
        except RoiCacheError as err:
            raise RoiCacheError(f"{err} (reading sample {token!r})") from err
        start, end = int(data["offsets"][position]), int(data["offsets"][position + 1])
        return {k: data[k][start:end].clone() for k in FIELDS}

    def read(self, token: str, image_size) -> dict:
        """ROIs of a sample in pixels of an image of `image_size` (H, W)."""
        rois = self.read_normalized(token)
        height, width = (float(s) for s in image_size)
        rois["boxes"] = rois["boxes"] * torch.tensor([width, height, width, height])
        return rois


def read_cache_manifest(root: Path) -> dict:
    path = root / "manifest.json"
    if not path.exists():
        raise RoiCacheError(
            f"no ROI cache at {root} (missing {path.name}); write one with "
            f"`python scripts/pseudo_labels.py cache_dir={root} ...`"
        )
    try:
        manifest = json.loads(path.read_text())
        manifest["version"]
    except (ValueError, KeyError, TypeError) as err:
        raise RoiCacheError(f"corrupt ROI cache manifest {path}: {err}") from err
    return manifest


def merge_caches(sources, dest, shard_size: int = 256) -> RoiCache:
    """Check every shard of `sources` and copy it into `dest` (shards already there are kept);
    format-1 caches are converted on the way. All sources must hold one detector version."""
    manifests = {Path(s): read_cache_manifest(Path(s)) for s in sources}
    versions = {}
    for root, manifest in manifests.items():
        description = manifest.get("detector") or {}
        versions.setdefault(cache_version(description), []).append(str(root))
    if len(versions) != 1:
        raise RoiCacheError(f"cannot merge ROI caches of different detector versions: {versions}")
    out = RoiCache.create(dest, next(iter(manifests.values())).get("detector") or {})
    for root, manifest in manifests.items():
        if manifest.get("format") == 1:
            _convert_format1(root, out, shard_size)
            continue
        source = RoiCache.open(root)
        source.refresh()
        for path, shard in source.shards.items():
            target = out.shard_dir / path.name
            if target.exists() and json.loads(target.read_text()).get("sha256") == shard["sha256"]:
                continue
            clash = [t for t in shard["samples"] if t in out.index]
            if clash:
                other = out.index[clash[0]][0]
                raise RoiCacheError(f"cannot merge shard {path}: sample {clash[0]!r} is already in {other}")
            source.shard(path)  # checksum and layout, before anything is copied
            tensor = out.shard_dir / shard["file"]
            atomic_write(tensor, lambda tmp, p=path, s=shard: shutil.copyfile(p.with_name(s["file"]), tmp))
            atomic_write(target, lambda tmp, p=path: shutil.copyfile(p, tmp))
            out.refresh()
    out.refresh()
    return out


def _convert_format1(root: Path, out: RoiCache, shard_size: int) -> None:
    """Format 1: `entries/<token>.pt` dicts with token, image_size, normalised ROI columns."""
    entries = []
    for path in sorted((root / "entries").glob("*.pt")):
        try:
            entry = torch.load(path, map_location="cpu", weights_only=True)
            fields = {k: entry[k] for k in FIELDS}
            token = str(entry["token"])
        except Exception as err:
            raise RoiCacheError(f"corrupt format-1 ROI cache entry {path}: {err}") from err
        if not out.has(token):  # format 1 did not record the camera count: the highest camera seen
            num_cams = int(fields["cam"].max()) + 1 if len(fields["cam"]) else 0
            entries.append(
                {"token": token, "image_size": entry["image_size"], "num_cams": num_cams, **fields}
            )
    for start in range(0, len(entries), shard_size):
        out.write_shard(f"format1-{root.name}-{start // shard_size:05d}", entries[start : start + shard_size])
    out.refresh()
