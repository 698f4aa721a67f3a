"""Clear errors for a missing or partial nuScenes install (DESIGN.md §4.2, §10).

Every message names the path that is missing, the config option that fixes it, and the way out that
needs no download (`data=synthetic`), because the devkit's own failures are bare asserts.
"""

from __future__ import annotations

import os
from pathlib import Path

TABLES = (
    "attribute",
    "calibrated_sensor",
    "category",
    "ego_pose",
    "instance",
    "log",
    "map",
    "sample",
    "sample_annotation",
    "sample_data",
    "scene",
    "sensor",
    "visibility",
)
SYNTHETIC_HINT = "or train without nuScenes on the built-in synthetic town: data=synthetic"


class NuScenesDataError(ValueError):
    """A part of the nuScenes install is unusable; the message names it and how to fix it."""


class NuScenesMissingError(NuScenesDataError, FileNotFoundError):
    """A part of the nuScenes install is missing (also a FileNotFoundError)."""


def missing(what: str, path: str | os.PathLike, fix: str) -> NuScenesMissingError:
    return NuScenesMissingError(f"nuScenes: {what} not found: {path}; {fix}; {SYNTHETIC_HINT}")


def check_layout(root: str | os.PathLike, version: str) -> Path:
    """Check the root, the version folder and its 13 tables before the devkit asserts on them."""
    root = Path(root).expanduser()
    if not root.is_dir():
        raise missing(
            "dataset root",
            root,
            "set data.dataset.root=<the folder holding v1.0-trainval/, samples/, maps/>",
        )
    table_dir = root / version
    if not table_dir.is_dir():
        found = sorted(p.name for p in root.glob("v1.0-*") if p.is_dir())
        raise missing(
            f"version folder {version!r}",
            table_dir,
            f"set data.dataset.version to one found in {root} ({found or 'none'})",
        )
    for table in TABLES:
        path = table_dir / f"{table}.json"
        if not path.is_file():
            raise missing(
                f"table {table!r}",
                path,
                f"re-extract the {version} metadata archive into data.dataset.root={root}",
            )
    return root


def check_map_masks(root: Path, map_records: list[dict]) -> None:
    for record in map_records:
        path = root / record["filename"]
        if not path.is_file():
            raise missing(
                "map mask",
                path,
                f"extract maps/*.png of the metadata archive into data.dataset.root={root}",
            )


def map_expansion_path(root: Path, location: str) -> Path:
    return root / "maps" / "expansion" / f"{location}.json"


def check_map_expansion(root: Path, locations: list[str]) -> None:
    for location in locations:
        path = map_expansion_path(root, location)
        if not path.is_file():
            raise missing(
                f"map expansion for {location!r}",
                path,
                "unzip nuScenes-map-expansion-v1.3 into <root>/maps/expansion/, or set "
                "data.dataset.require_map=false (drivable_boundary is then empty and the "
                "intersection metric meaningless)",
            )


def check_can_bus_dir(can_root: Path) -> None:
    path = can_root / "can_bus"
    if not path.is_dir():
        raise missing(
            "CAN bus expansion folder",
            path,
            "unzip can_bus.zip there (or point data.dataset.can_bus_root at its parent), or set "
            "data.dataset.require_can_bus=false to derive ego_status from ego-pose finite differences",
        )


def check_image(path: Path) -> None:
    if not path.is_file():
        raise missing(
            "camera image",
            path,
            "extract the samples/ (keyframe camera) archives into data.dataset.root",
        )


def index_missing(path: Path, root: Path, version: str) -> NuScenesMissingError:
    return NuScenesMissingError(
        f"nuScenes: compact index not found: {path}; build it once with "
        f"`python scripts/prepare_nuscenes.py --root {root} --version {version} --out {path}` "
        f"(or set data.dataset.build_index=true to build it now); {SYNTHETIC_HINT}"
    )
