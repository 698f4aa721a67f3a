"""nuScenes through the official devkit (DESIGN.md §4.2): compact index, dataset, clear errors."""

from uad.data.nuscenes.dataset import NuScenesDataset
from uad.data.nuscenes.errors import NuScenesDataError, NuScenesMissingError
from uad.data.nuscenes.index import build_index
from uad.data.nuscenes.index_io import default_index_path, load_index, save_index
from uad.data.nuscenes.splits import official_split

__all__ = [
    "NuScenesDataError",
    "NuScenesMissingError",
    "NuScenesDataset",
    "build_index",
    "default_index_path",
    "load_index",
    "official_split",
    "save_index",
]
