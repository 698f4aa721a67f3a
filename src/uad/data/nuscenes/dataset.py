"""NuScenesDataset: the real data source of DESIGN.md §4.2, producing the batch of §3.

Everything but the pixels comes from the compact index (index.py), built once by
`scripts/prepare_nuscenes.py`. A missing index is an error that prints the command that builds it;
`build_index=true` builds it on the fly instead (with a warning: on v1.0-trainval this loads the
devkit tables, minutes and several GB of RAM, in every process that starts without an index).
`rig` picks the cameras by name (default all six; `stp3` reads CAM_FRONT, CAM_FRONT_LEFT,
CAM_FRONT_RIGHT, CAM_BACK); their calibration always comes from nuScenes, not from the rig file.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import torch

from uad.classes import metric_class_mask
from uad.data.batch import CAMERA_NAMES
from uad.data.images import lidar2img
from uad.data.nuscenes.errors import (
    NuScenesDataError,
    check_can_bus_dir,
    check_image,
    check_layout,
    check_map_expansion,
    index_missing,
)
from uad.data.nuscenes.images import load_images
from uad.data.nuscenes.index import build_index as build_index_arrays
from uad.data.nuscenes.index_io import default_index_path, load_index, save_index, table_signature
from uad.data.nuscenes.map_boundary import RoadBoundary
from uad.data.nuscenes.splits import split_scenes
from uad.data.nuscenes.targets import ego_motion, future_trajectory, gt_boxes, occupancy, queue_frames
from uad.data.rig import load_rig
from uad.geometry import command_from_trajectory

_LOADED: dict[tuple, dict] = {}  # train and val datasets of one process share one index in memory


class NuScenesDataset(torch.utils.data.Dataset):
    """Keyframes of one split of a nuScenes install, as per-sample dicts of `batch.SAMPLE_SPEC`."""

    def __init__(
        self,
        root: str,
        version: str = "v1.0-trainval",
        split: str = "train",
        labeler=None,
        image_size=(360, 640),
        queue_length: int = 2,
        index_path: str | None = None,
        occupancy_classes: str = "vehicle",
        require_can_bus: bool = True,
        require_map: bool = True,
        build_index: bool = False,
        can_bus_root: str | None = None,
        split_map: dict | None = None,
        rig="nuscenes",
    ):
        if image_size is None or len(image_size) != 2 or min(int(v) for v in image_size) <= 0:
            raise ValueError(
                f"nuScenes: image_size must be [H, W] of positive ints, got {image_size} "
                "(set data.dataset.image_size when model.image_size is null)"
            )
        if int(queue_length) < 1:
            raise ValueError(f"nuScenes: queue_length must be >= 1, got {queue_length}")
        self.camera_names = load_rig(rig).names
        unknown = [n for n in self.camera_names if n not in CAMERA_NAMES]
        if unknown:
            raise NuScenesDataError(
                f"nuScenes: rig {rig!r} names camera(s) {unknown} that nuScenes does not have ({list(CAMERA_NAMES)})"
            )
        self.cams = np.array([CAMERA_NAMES.index(n) for n in self.camera_names])  # index columns used
        self.root = check_layout(root, version)
        self.version, self.split, self.labeler = version, split, labeler
        self.image_size = (int(image_size[0]), int(image_size[1]))
        self.queue_length = int(queue_length)
        self.metric_mask = np.array(metric_class_mask(occupancy_classes), dtype=bool)
        path = Path(index_path).expanduser() if index_path else default_index_path(self.root, version)
        can_root = Path(can_bus_root).expanduser() if can_bus_root else self.root
        if not path.is_file():
            if not build_index:
                raise index_missing(path, self.root, version)
            warnings.warn(
                f"nuScenes: no compact index at {path}; building it now (build_index=true)", stacklevel=2
            )
            arrays = build_index_arrays(self.root, version, can_root, require_can_bus, require_map)
            save_index(arrays, path, self.root, version)
        self.index = _load_shared(path, self.root, version)
        self._check_index(path, can_root, require_can_bus, require_map)
        self.official_split, scenes = split_scenes(version, split, split_map)
        names = self.index["scene_name"]
        chosen = np.flatnonzero([scenes is None or str(n) in scenes for n in names])
        starts = self.index["scene_start"]
        self.keyframes = np.concatenate([np.arange(starts[s], starts[s + 1]) for s in chosen] or [[]]).astype(
            int
        )
        if len(self.keyframes) == 0:
            raise NuScenesDataError(
                f"nuScenes: split {split!r} (official {self.official_split!r}) has no scenes in "
                f"{self.root / version} (scenes there: {[str(n) for n in names[:5]]}...); pick another "
                "data.dataset.version, or map uad splits with data.dataset.split_map"
            )
        self.boundary = RoadBoundary(self.index)
        check_image(
            self.root / self.index["cam_file"][self.keyframes[0], 0].decode()
        )  # fail fast, not in a worker

    def _check_index(self, path: Path, can_root: Path, require_can_bus: bool, require_map: bool) -> None:
        meta = self.index["meta"]
        if self.index["cam_file"].shape[1] != len(CAMERA_NAMES):
            raise NuScenesDataError(f"nuScenes: index {path} holds {self.index['cam_file'].shape[1]} cameras")
        if require_can_bus and not meta["can_bus_dir_found"]:
            check_can_bus_dir(can_root)
            raise NuScenesDataError(
                f"nuScenes: index {path} was built without the CAN bus; rebuild it with "
                f"`python scripts/prepare_nuscenes.py --root {self.root} --version {self.version}`"
            )
        if require_map:
            needed = sorted(set(map(str, self.index["scene_location"])) - set(meta["map_locations"]))
            check_map_expansion(self.root, needed)
            if needed:
                raise NuScenesDataError(
                    f"nuScenes: index {path} was built without the map expansion of {needed}; rebuild it"
                )

    def locate(self, scene: str, frame: int) -> int:
        """Dataset position of keyframe `frame` of scene `scene` (for previews and tests)."""
        names = self.index["scene_name"][self.index["scene"][self.keyframes]]
        hits = np.flatnonzero((names == scene) & (self.index["frame"][self.keyframes] == frame))
        if len(hits) == 0:
            raise KeyError(f"nuScenes: no keyframe {frame} of scene {scene!r} in split {self.split!r}")
        return int(hits[0])

    def __len__(self) -> int:
        return len(self.keyframes)

    def sample_token(self, i: int) -> str:
        """The token of keyframe `i` from the index alone (pseudo-label resume reads no image)."""
        return self.index["token"][int(self.keyframes[i])].decode()

    def planning_inputs(self) -> dict[str, torch.Tensor]:
        """The non-camera inputs and the expert trajectory of every keyframe of the split from the
        index alone (no images): what the non-visual baselines are fitted on (`uad.baselines`).
        ego_motion [S, Q, 4, 4], ego_status [S, 6], command [S], gt_traj [S, T, 2], gt_traj_mask [S, T]."""
        ix = self.index
        scenes = ix["scene"][self.keyframes]
        firsts, ends = ix["scene_start"][scenes], ix["scene_start"][scenes + 1]
        motions, trajs, masks = [], [], []
        for k, first, end in zip(self.keyframes, firsts, ends):
            frames = queue_frames(int(k), int(first), self.queue_length)
            motions.append(ego_motion(ix["lidar2global"], frames, int(k)))
            traj, mask = future_trajectory(ix["lidar2global"], int(k), int(end))
            trajs.append(traj)
            masks.append(mask)
        traj = torch.from_numpy(np.stack(trajs)).float()
        mask = torch.from_numpy(np.stack(masks)).float()
        return {
            "ego_motion": torch.from_numpy(np.stack(motions)).float(),
            "ego_status": torch.from_numpy(ix["ego_status"][self.keyframes].copy()).float(),
            "command": command_from_trajectory(traj, mask),
            "gt_traj": traj,
            "gt_traj_mask": mask,
        }

    def __getitem__(self, i: int) -> dict:
        ix = self.index
        k = int(self.keyframes[i])
        scene = int(ix["scene"][k])
        first, end = int(ix["scene_start"][scene]), int(ix["scene_start"][scene + 1])
        token = ix["token"][k].decode()
        frames = queue_frames(k, first, self.queue_length)
        loaded: dict[int, torch.Tensor] = {}
        for f in dict.fromkeys(frames):
            files = ix["cam_file"][f][self.cams]
            loaded[f] = load_images([self.root / p.decode() for p in files], self.image_size)
        c = self.cams
        projections = np.stack(
            [
                lidar2img(
                    ix["cam_intrinsic"][f][c],
                    ix["cam_from_lidar"][f][c],
                    ix["cam_size"][f][c],
                    self.image_size,
                )
                for f in frames
            ]
        )  # (Q, N, 4, 4)
        if not np.isfinite(projections).all():
            raise ValueError(f"nuScenes: sample {token}: key 'lidar2img' holds non-finite values")
        traj, mask = future_trajectory(ix["lidar2global"], k, end)
        traj_t = torch.from_numpy(traj).float()
        mask_t = torch.from_numpy(mask).float()
        boxes_3d, boxes_2d = gt_boxes(ix, k, projections[-1], self.image_size)
        location = str(ix["scene_location"][scene])
        sample = {
            "images": torch.stack([loaded[f] for f in frames]),  # (Q, N, 3, H, W)
            "lidar2img": torch.from_numpy(projections).float(),
            "ego_motion": torch.from_numpy(ego_motion(ix["lidar2global"], frames, k)).float(),
            "ego_status": torch.from_numpy(ix["ego_status"][k].copy()).float(),
            "command": command_from_trajectory(traj_t[None], mask_t[None])[0],
            "gt_traj": traj_t,
            "gt_traj_mask": mask_t,
            "occupancy": occupancy(ix, k, mask, self.metric_mask),
            "drivable_boundary": self.boundary(location, ix["lidar2global"][k]),
            "gt_boxes_3d": boxes_3d,
            "gt_boxes_2d": boxes_2d,
            "meta": {
                "token": token,
                "scene": str(ix["scene_name"][scene]),
                "frame": int(ix["frame"][k]),
                "timestamp": float(ix["timestamp"][k]),
                "split": self.split,
                "official_split": self.official_split,
                "version": self.version,
                "location": location,
                "image_size": self.image_size,
                "camera_names": self.camera_names,
                "image_files": [p.decode() for p in ix["cam_file"][k][self.cams]],
                "ego_status_can_bus": bool(ix["ego_status_can_bus"][k]),
            },
        }
        if self.labeler is not None:
            sample.update(self.labeler(sample))
        return sample


def _load_shared(path: Path, root: Path, version: str) -> dict:
    stat = path.stat()
    tables = tuple(table_signature(root, version).values())  # a table edit re-runs the staleness check
    key = (str(path.resolve()), stat.st_mtime_ns, stat.st_size, tables)
    if key not in _LOADED:
        _LOADED.clear()
        _LOADED[key] = load_index(path, root, version)
    return _LOADED[key]
