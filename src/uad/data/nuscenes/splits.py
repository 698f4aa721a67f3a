"""uad split names (train / val / test) -> official nuScenes scene splits of the devkit.

v1.0-mini: train -> mini_train, val -> mini_val, test -> mini_val (mini has no test scenes).
v1.0-trainval (and custom versions): train -> train, val -> val, test -> val: the official test
split ships without annotations, so uad's "test" evaluates on val. v1.0-test: test -> test.
An official name (e.g. `mini_train`, `train_detect`) and `all` (every scene of the version) are
accepted as they are; `split_map` overrides the table for custom installs.
"""

from __future__ import annotations

from nuscenes.utils.splits import create_splits_scenes

DEFAULT_SPLIT_MAP = {
    "v1.0-mini": {"train": "mini_train", "val": "mini_val", "test": "mini_val"},
    "v1.0-test": {"test": "test"},
}
TRAINVAL_SPLIT_MAP = {"train": "train", "val": "val", "test": "val"}


def official_split(version: str, split: str, split_map: dict | None = None) -> str:
    """The official split name that `split` reads in `version`."""
    table = dict(split_map) if split_map else DEFAULT_SPLIT_MAP.get(version, TRAINVAL_SPLIT_MAP)
    return table.get(split, split)


def split_scenes(version: str, split: str, split_map: dict | None = None) -> tuple[str, set[str] | None]:
    """(official split name, scene names in it); None means every scene of the version."""
    name = official_split(version, split, split_map)
    if name == "all":
        return name, None
    official = create_splits_scenes()
    if name not in official:
        raise ValueError(
            f"nuScenes: unknown split {split!r} (official {name!r}) for {version}; use train, val, test, "
            f"all or an official split name ({', '.join(sorted(official))}), or set data.dataset.split_map"
        )
    return name, set(official[name])
