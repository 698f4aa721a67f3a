"""RawLogDataset: unlabeled camera logs (docs/raw_logs.md) as the batch of DESIGN.md §3.

Everything comes from the log itself: images and `lidar2img` from the frames and the calibration;
`ego_motion`, `gt_traj` (the planning-frame origin at 0.5 s steps after the keyframe, interpolated
from the ego poses; masked past the last pose), `command` (UniAD rule on that trajectory) from the
ego poses; `ego_status` from can.csv (the message nearest to the keyframe within `can_max_gap_s`) or
else from pose differences over the keyframes, as nuScenes does. A log with keyframes.csv (a nuScenes
export) has its keyframes listed: the trajectory's points are the next keyframes' origins, as in
`data=nuscenes`, so one keyframe read either way is one sample. ROIs come from a real detector
(`detector=grounding_dino`, or `cached` after scripts/pseudo_labels.py); `gt2d` and `simulated` need
ground truth a raw log does not have and are refused. The evaluation-only keys are present but empty
(no occupancy, no road boundary, no boxes; `meta["ground_truth"] = False`): L2 is meaningful on a raw
log, collision and intersection rates are not, and the metrics read the flag to report them as not
available (null in metrics.json, "n/a" in the tables) instead of a perfect 0.

`root` is a folder of logs (one sub-folder each) or one log; `splits` maps a split to log names
(null: every log of `root`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from uad.data import batch as contract
from uad.data.ego_status import can_ego_status, pose_ego_status
from uad.data.images import decode_rgb, lidar2img
from uad.data.poses import rigid_inverse
from uad.data.raw_log.errors import RawLogError, RawLogMissingError
from uad.data.raw_log.keyframes import build_keyframes, ego_poses, future_times
from uad.data.raw_log.reader import CALIBRATION, read_log
from uad.geometry import command_from_trajectory

NO_GROUND_TRUTH = ("gt2d", "simulated")  # ROI sources that read GT boxes


def log_folders(root: Path, names) -> list[Path]:
    """The log folders of `root` (itself when it is a log), or those named in `names`."""
    if not root.is_dir():
        raise RawLogMissingError(f"raw log: folder {root} not found (set data.dataset.root)")
    if names is not None:
        missing = [n for n in names if not (root / n).is_dir()]
        if missing:
            found = sorted(p.name for p in root.iterdir() if p.is_dir())
            raise RawLogMissingError(
                f"raw log: log folder(s) {missing} not found in {root} (folders there: {found})"
            )
        return [root / n for n in names]
    if (root / CALIBRATION).is_file():
        return [root]
    folders = sorted(p for p in root.iterdir() if (p / CALIBRATION).is_file())
    if not folders:
        raise RawLogMissingError(f"raw log: no log folder (a folder with {CALIBRATION}) in {root}")
    return folders


class RawLogDataset(torch.utils.data.Dataset):
    def __init__(
        self,
        root: str,
        split: str = "train",
        labeler=None,
        image_size=(128, 224),
        queue_length: int = 2,
        splits: dict | None = None,
        keyframe_interval_s: float = 0.5,
        match_tolerance_s: float = 0.05,
        can_max_gap_s: float = 0.5,
    ):
        source = getattr(getattr(labeler, "roi_source", None), "name", None)
        if source in NO_GROUND_TRUTH:
            raise RawLogError(
                f"raw log: detector={source} reads ground-truth boxes, which a raw log does not have; "
                "use detector=grounding_dino, or detector=cached after scripts/pseudo_labels.py data=raw_log"
            )
        if image_size is None or len(image_size) != 2 or min(int(v) for v in image_size) <= 0:
            raise ValueError(f"raw log: image_size must be [H, W] of positive ints, got {image_size}")
        if int(queue_length) < 1:
            raise ValueError(f"raw log: queue_length must be >= 1, got {queue_length}")
        if not 0 <= match_tolerance_s < keyframe_interval_s / 2:
            raise ValueError(
                f"raw log: need 0 <= match_tolerance_s < keyframe_interval_s / 2, got {match_tolerance_s}, {keyframe_interval_s}"
            )
        names = (splits or {}).get(split)
        self.split, self.labeler = split, labeler
        self.image_size, self.queue_length = (int(image_size[0]), int(image_size[1])), int(queue_length)
        self.interval_us = int(round(keyframe_interval_s * 1e6))
        self.logs, self.keyframes, self.status, self.from_can = [], [], [], []
        for folder in log_folders(Path(root).expanduser(), names):
            log = read_log(folder)
            keys = build_keyframes(log, keyframe_interval_s, match_tolerance_s)
            status, from_can = _ego_status(log, keys, can_max_gap_s)
            self.logs.append(log)
            self.keyframes.append(keys)
            self.status.append(status)
            self.from_can.append(from_can)
        self.camera_names = tuple(c.name for c in self.logs[0].cameras)
        for log in self.logs[1:]:
            names_here = tuple(c.name for c in log.cameras)
            if names_here != self.camera_names:
                raise RawLogError(
                    f"raw log {log.folder / CALIBRATION}: cameras {list(names_here)} differ from "
                    f"{list(self.camera_names)} of log {self.logs[0].name}; one split needs one rig"
                )
        self.items = [(i, k) for i, keys in enumerate(self.keyframes) for k in range(len(keys.times_us))]

    def __len__(self) -> int:
        return len(self.items)

    def sample_token(self, index: int) -> str:
        log, k = self.items[index]
        return f"{self.logs[log].name}-{self.keyframes[log].times_us[k]}"

    def _queue(self, k: int) -> list[int]:
        """Keyframes oldest..current; history before the log's start repeats its first keyframe."""
        return [max(0, k - self.queue_length + 1 + q) for q in range(self.queue_length)]

    def _targets(self, log_id: int, k: int) -> dict:
        """Everything the ego poses (and CAN) give: ego_motion, ego_status, command, gt_traj (+ mask)."""
        log, keys = self.logs[log_id], self.keyframes[log_id]
        now = keys.lidar2global[k]
        future_us, valid = future_times(keys, k, contract.NUM_FUTURE_STEPS, self.interval_us, log.pose_us[-1])
        mask = valid.astype(np.float64)
        future = ego_poses(log, future_us) @ log.plan2ego  # (T, 4, 4)
        traj = (rigid_inverse(now)[None] @ future[:, :, 3:])[:, :2, 0] * mask[:, None]
        traj_t, mask_t = torch.from_numpy(traj).float(), torch.from_numpy(mask).float()
        return {
            "ego_motion": torch.from_numpy(
                rigid_inverse(now)[None] @ keys.lidar2global[self._queue(k)]
            ).float(),
            "ego_status": torch.from_numpy(self.status[log_id][k]).float(),
            "command": command_from_trajectory(traj_t[None], mask_t[None])[0],
            "gt_traj": traj_t,
            "gt_traj_mask": mask_t,
        }

    def planning_inputs(self) -> dict[str, torch.Tensor]:
        """Non-camera inputs and trajectories of every keyframe, no images (for `uad.baselines`)."""
        rows = [self._targets(log, k) for log, k in self.items]
        return {key: torch.stack([r[key] for r in rows]) for key in rows[0]}

    def __getitem__(self, index: int) -> dict:
        log_id, k = self.items[index]
        log, keys = self.logs[log_id], self.keyframes[log_id]
        sample, frames = self._targets(log_id, k), self._queue(k)
        sizes = np.array([c.size for c in log.cameras])
        intrinsic = np.stack([c.intrinsic for c in log.cameras])
        # each queued frame projects from its own planning frame, as nuScenes (ego_motion aligns them)
        projections = np.stack(
            [lidar2img(intrinsic, keys.cam_from_lidar[f], sizes, self.image_size) for f in frames]
        )  # (Q, N, 4, 4)
        sample["images"] = torch.stack([self._load(keys.files[f]) for f in frames])  # (Q, N, 3, H, W)
        sample["lidar2img"] = torch.from_numpy(projections).float()
        sample["occupancy"] = torch.zeros(
            contract.NUM_FUTURE_STEPS, contract.OCCUPANCY_SIZE, contract.OCCUPANCY_SIZE, dtype=torch.bool
        )
        sample["drivable_boundary"] = torch.zeros(
            contract.BOUNDARY_SIZE, contract.BOUNDARY_SIZE, dtype=torch.bool
        )
        sample["gt_boxes_3d"] = {
            k_: torch.zeros(0, *s, dtype=d) for k_, (d, s) in contract.GT_BOXES_3D_SPEC.items()
        }
        sample["gt_boxes_2d"] = {
            k_: torch.zeros(0, *s, dtype=d) for k_, (d, s) in contract.GT_BOXES_2D_SPEC.items()
        }
        sample["meta"] = {
            "token": self.sample_token(index),
            "scene": log.name,
            "frame": k,
            "timestamp": float(keys.times_us[k]) * 1e-6,
            "split": self.split,
            "image_size": self.image_size,
            "camera_names": self.camera_names,
            "image_files": [str(p) for p in keys.files[k]],
            "frame_timestamps_us": keys.frame_us[k].tolist(),
            "ego_status_can_bus": bool(self.from_can[log_id][k]),
            "ground_truth": False,
        }
        if self.labeler is not None:
            sample.update(self.labeler(sample))
        return sample

    def _load(self, files: list[Path]) -> torch.Tensor:
        out = torch.empty(len(files), 3, *self.image_size)
        for n, path in enumerate(files):
            try:
                out[n] = decode_rgb(path, self.image_size)
            except (OSError, ValueError, SyntaxError) as err:
                raise RawLogError(f"raw log: camera frame {path} failed to decode ({err})") from err
        return contract.normalize_images(out)


def _ego_status(log, keys, max_gap_s: float) -> tuple[np.ndarray, np.ndarray]:
    """[K, 6] float32 and from-CAN flags [K]: nearest can.csv row within max_gap_s, else pose differences."""
    status = pose_ego_status(keys.times_us * 1e-6, keys.ego2global, keys.lidar2global)
    from_can = np.zeros(len(keys.times_us), dtype=bool)
    if log.can_us is not None and len(log.can_us):
        nearest = np.abs(log.can_us[None, :] - keys.times_us[:, None]).argmin(axis=1)
        from_can = np.abs(log.can_us[nearest] - keys.times_us) <= max_gap_s * 1e6
        rot = log.plan2ego[:3, :3]
        for k in np.flatnonzero(from_can):
            row = log.can[nearest[k]]
            status[k] = can_ego_status(row[0:3], row[3:6], row[6:9], rot)
    return status.astype(np.float32), from_can
