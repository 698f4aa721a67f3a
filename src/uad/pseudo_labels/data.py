"""The samples of a split that the cache does not hold yet, as the predict loop's dataset.

Tokens come from `dataset.sample_token(i)` (no image is read), so a resumed job skips finished samples
without building them, and every rank computes the same list before any rank writes (ranks only write
after the process group's rendezvous). A shard of this split that names a sample the split does not
have is an error: it came from another data source or dataset version. Every shard's checksum is
checked first: a damaged shard is an error naming it, not a set of samples silently taken as done.
"""

from __future__ import annotations

import hashlib

import torch

from uad.labels.cache import RoiCache, RoiCacheError


def split_tokens(dataset) -> list[str]:
    lookup = getattr(dataset, "sample_token", None)
    if not callable(lookup):
        raise TypeError(
            f"{type(dataset).__name__} has no sample_token(index): pseudo-labelling needs each sample's "
            f"token without building the sample, to skip the finished ones"
        )
    return [str(lookup(i)) for i in range(len(dataset))]


def pending_indices(
    dataset, cache: RoiCache, split: str, limit: int | None, part: int = 0, parts: int = 1
) -> tuple[list[int], list[str]]:
    """Indices of this job's part (every `parts`-th of the first `limit` samples, from `part`) not yet
    in `cache`, and the tokens of the whole split."""
    if not 0 <= int(part) < int(parts):
        raise ValueError(f"part must be in [0, parts), got part={part}, parts={parts}")
    tokens = split_tokens(dataset)
    known = set(tokens)
    cache.refresh()
    cache.verify()  # a shard counts as done only if its bytes are the ones its manifest vouches for
    for path, manifest in cache.shards.items():
        if manifest.get("split") != split:
            continue
        unknown = [t for t in manifest["samples"] if t not in known]
        if unknown:
            raise RoiCacheError(
                f"ROI cache shard {path} holds {len(unknown)} samples that split {split!r} of this data "
                f"source does not have (first: {unknown[0]!r}); it belongs to another dataset: move it out"
            )
    end = len(tokens) if limit is None else min(int(limit), len(tokens))
    return [i for i in range(int(part), end, int(parts)) if tokens[i] not in cache.index], tokens


def digest(indices: list[int]) -> int:
    """A 62-bit fingerprint of a pending list (ranks compare theirs before predicting)."""
    blob = ",".join(map(str, indices)).encode()
    return int(hashlib.sha1(blob).hexdigest()[:15], 16)


class PendingSamples(torch.utils.data.Dataset):
    """The current frame of each pending sample: images (Ncam, 3, H, W), token, image_size."""

    def __init__(self, dataset, indices: list[int]):
        self.dataset, self.indices = dataset, indices

    def __len__(self) -> int:
        return len(self.indices)

    def __getitem__(self, i: int) -> dict:
        sample = self.dataset[self.indices[i]]
        meta = sample["meta"]
        return {"images": sample["images"][-1], "token": str(meta["token"]), "image_size": meta["image_size"]}


def collate(items: list[dict]) -> dict:
    return {
        "images": torch.stack([it["images"] for it in items]),  # (S, Ncam, 3, H, W)
        "token": [it["token"] for it in items],
        "image_size": [tuple(int(s) for s in it["image_size"]) for it in items],
    }
