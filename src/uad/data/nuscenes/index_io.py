"""Save / load the compact index (an uncompressed .npz of plain arrays, no pickles).

The file is written atomically (temporary file + rename) so an interrupted build never leaves a
truncated index behind, and it records the byte sizes of the tables it was built from: a dataset
whose tables changed since then gets an error that says how to rebuild, not silently stale data.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path

import numpy as np

from uad.data.nuscenes.errors import TABLES, NuScenesDataError

FORMAT = 1


def default_index_path(root: str | Path, version: str) -> Path:
    """Next to the dataset: <root>/uad_index_<version>.npz."""
    return Path(root).expanduser() / f"uad_index_{version}.npz"


def table_signature(root: Path, version: str) -> dict[str, int]:
    return {t: (root / version / f"{t}.json").stat().st_size for t in TABLES}


def save_index(index: dict[str, np.ndarray], path: str | Path, root: Path, version: str) -> Path:
    """Write `index` to `path` atomically, stamping the format and the table signature into its meta."""
    path = Path(path)
    meta = json.loads(str(index["meta_json"]))
    meta.update(format=FORMAT, tables=table_signature(Path(root), version))
    arrays = {**index, "meta_json": np.array(json.dumps(meta))}
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            np.savez(handle, **arrays)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def load_index(path: str | Path, root: Path, version: str) -> dict[str, np.ndarray]:
    """Read an index and check that it belongs to `root`/`version` as they are now."""
    path = Path(path)
    rebuild = f"rebuild it: python scripts/prepare_nuscenes.py --root {root} --version {version} --out {path}"
    try:
        with np.load(path, allow_pickle=False) as data:
            index = {key: data[key] for key in data.files}
        meta = json.loads(str(index["meta_json"]))
    except (OSError, ValueError, KeyError) as err:
        raise NuScenesDataError(f"nuScenes: compact index {path} is unreadable ({err}); {rebuild}") from err
    if meta.get("format") != FORMAT or meta.get("version") != version:
        raise NuScenesDataError(
            f"nuScenes: compact index {path} holds format {meta.get('format')} of {meta.get('version')!r}, "
            f"expected format {FORMAT} of {version!r}; {rebuild}"
        )
    now = table_signature(root, version)
    changed = [t for t in TABLES if meta.get("tables", {}).get(t) != now[t]]
    if changed:
        raise NuScenesDataError(
            f"nuScenes: compact index {path} is stale: tables {changed} of {root / version} changed since it "
            f"was built; {rebuild}"
        )
    index["meta"] = meta
    return index
