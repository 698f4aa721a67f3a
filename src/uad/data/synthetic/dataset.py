"""`SyntheticTownDataset`: the embedded default data source (DESIGN.md §4.1), one sample per keyframe.

Index i is (scene i // 40, keyframe i % 40) of the split; a sample is a pure function of (split seed,
scene, keyframe). Scenes are simulated on first use and kept per process (each DataLoader worker has
its own cache, nothing large is pickled to workers); pixels are rendered on demand, optionally cached
on disk. With a `labeler` the sample also gets `rois` and `bev_mask` (computed after everything else).
The cameras are a rig of conf/rig/ (`rig`: a name, a rig YAML or its mapping; default the nuScenes six);
N in `images [Q, N, 3, H, W]` and `meta["camera_names"]` follow it.

The train split may add driven samples after its clean ones (DESIGN.md §11): `recovery` (a
`uad.closed_loop.recovery.RecoveryConfig` mapping: the expert's disturbed drives, recorded once into a
round file) and `driven` (paths of drive rounds, e.g. on-policy aggregation rounds). Each is replayed
(`uad.data.synthetic.driven`) and rendered like a clean sample; its label is the expert's plan from the
ego's actual state. Val and test never read them, so their samples stay exactly as without.
With `target_point` (a distance in metres, default off) every sample also gets the route's target
point (`uad.data.synthetic.target_point`), a non-camera input some models and baselines read.
`crossers` (default 0) adds that many pedestrians crossing the ego's route to every train scene (more
of the situations only the cameras resolve); val and test scenes never get them.
"""

from __future__ import annotations

import hashlib
import time
from collections import OrderedDict
from collections.abc import Mapping
from contextlib import contextmanager

import numpy as np
import torch
from torch.utils.data import Dataset

from uad.classes import CLASSES, METRIC_CLASSES
from uad.data import batch as contract
from uad.data.rig import load_rig
from uad.data.synthetic import targets
from uad.data.synthetic.cache import SampleCache
from uad.data.synthetic.driven import DrivenScene, episode_key, load_round, replay, sample_index
from uad.data.synthetic.render import (
    BARRIER,
    BUILDING,
    CONE,
    PEDESTRIAN,
    PLAIN,
    VEHICLE,
    FrameScene,
    Renderer,
)
from uad.data.synthetic.rig import CameraRig
from uad.data.synthetic.simulation import KEYFRAMES, REASONS, Scene, simulate_scene
from uad.data.synthetic.target_point import check_distance, scene_target
from uad.geometry import command_from_trajectory

DEFAULT_SCENES = {"train": 48, "val": 8, "test": 8}
DEFAULT_SEEDS = {"train": 1001, "val": 2002, "test": 3003}
STYLES = {
    "pedestrian": PEDESTRIAN,
    "barrier": BARRIER,
    "traffic_cone": CONE,
    "motorcycle": PLAIN,
    "bicycle": PLAIN,
}
CLASS_STYLE = np.array([STYLES.get(name, VEHICLE) for name in CLASSES])
BUILDING_RANGE = 250.0


@contextmanager
def single_thread():
    """Run torch single-threaded: the renderer's small elementwise ops lose badly to thread contention
    on a shared CPU (DataLoader workers are single-threaded already)."""
    threads = torch.get_num_threads()
    if threads != 1:
        torch.set_num_threads(1)
    try:
        yield
    finally:
        if threads != 1:
            torch.set_num_threads(threads)


class SyntheticTownDataset(Dataset):
    def __init__(
        self,
        split: str = "train",
        labeler=None,
        image_size=(128, 224),
        queue_length: int = 2,
        num_scenes: Mapping | None = None,
        seeds: Mapping | None = None,
        occupancy_classes: str = "vehicle",
        cache_dir: str | None = None,
        box_range: float = 60.0,
        render_range: float = 100.0,
        scene_cache: int = 64,
        rig="nuscenes",
        recovery: Mapping | None = None,
        driven: list | None = None,
        raster_splits=("train", "val", "test"),
        target_point: float | None = None,
        crossers: int = 0,
    ):
        num_scenes = dict(DEFAULT_SCENES if num_scenes is None else num_scenes)
        seeds = dict(DEFAULT_SEEDS if seeds is None else seeds)
        if split not in num_scenes or split not in seeds:
            raise ValueError(
                f"synthetic town: unknown split {split!r}; num_scenes has {sorted(num_scenes)}, seeds has {sorted(seeds)}"
            )
        if len(set(seeds.values())) != len(seeds):
            raise ValueError(
                f"synthetic town: seeds must differ between splits (disjoint scenes), got {seeds}"
            )
        if int(num_scenes[split]) <= 0:
            raise ValueError(f"synthetic town: num_scenes.{split} must be > 0, got {num_scenes[split]}")
        if int(queue_length) < 1:
            raise ValueError(f"synthetic town: queue_length must be >= 1, got {queue_length}")
        if occupancy_classes not in METRIC_CLASSES:
            raise ValueError(
                f"synthetic town: occupancy_classes must be one of {list(METRIC_CLASSES)}, got {occupancy_classes!r}"
            )
        if not 0 < box_range <= render_range:
            raise ValueError(
                f"synthetic town: need 0 < box_range <= render_range, got {box_range}, {render_range}"
            )
        if len(image_size) != 2:
            raise ValueError(f"synthetic town: image_size must be [H, W], got {list(image_size)}")
        if int(crossers) < 0:
            raise ValueError(f"synthetic town: crossers must be >= 0, got {crossers}")
        self.split, self.labeler = split, labeler
        # extra route crossers: the train split's scenes only, so val/test stay the scenes of every table
        self.crossers = int(crossers) if split == "train" else 0
        self.target_distance = check_distance(target_point, "synthetic town")
        self.image_size = (int(image_size[0]), int(image_size[1]))
        self.queue_length, self.num_scenes, self.seed = (
            int(queue_length),
            int(num_scenes[split]),
            int(seeds[split]),
        )
        self.occupancy_classes, self.box_range, self.render_range = (
            occupancy_classes,
            float(box_range),
            float(render_range),
        )
        self.rig = CameraRig(self.image_size, rig=rig)
        self.lidar2img = torch.from_numpy(self.rig.lidar2img()).float()
        # evaluation rasters (occupancy, road boundary): a third of a sample's cost, read by no training step
        self.rasters = split in tuple(raster_splits)
        tag = f"{split}-{self.seed}-{self.image_size[0]}x{self.image_size[1]}-q{self.queue_length}-{occupancy_classes}-r{box_range:g}"
        if not self.rasters:
            tag += "-norasters"
        if self.crossers:
            tag += f"-crossers{self.crossers}"
        if self.rig.rig != load_rig("nuscenes"):  # the default rig keeps the cache tags of earlier runs
            tag += f"-rig-{self.rig.rig.name}-{hashlib.sha1(repr(self.rig.rig).encode()).hexdigest()[:8]}"
        self.cache = SampleCache(cache_dir, tag) if cache_dir else None
        self.scene_cache = int(scene_cache)
        self.rounds, self.round_paths = (
            self._driven_rounds(recovery, driven) if split == "train" else ([], [])
        )
        self.driven_index = sample_index(self.rounds)
        self._scenes: OrderedDict = OrderedDict()
        self._renderer = None
        self.timings = {
            "simulate": 0.0,
            "render": 0.0,
            "targets": 0.0,
            "labels": 0.0,
            "total": 0.0,
            "samples": 0,
        }

    def _driven_rounds(self, recovery, driven) -> tuple[list, list]:
        paths = [str(p) for p in (driven or [])]
        if recovery:
            from uad.closed_loop.recovery import RecoveryConfig, recovery_round

            config = RecoveryConfig(**dict(recovery))
            if config.episodes:
                paths.insert(0, str(recovery_round(config)))
        return [load_round(p) for p in paths], paths

    def sample_kinds(self) -> np.ndarray:
        """[len] the source of every sample: "clean", or the kind of its drive round."""
        kinds = [self.rounds[r]["kind"] for r, _, _ in self.driven_index]
        return np.array(["clean"] * self.num_clean + kinds)

    @property
    def num_clean(self) -> int:
        return self.num_scenes * KEYFRAMES

    def __len__(self) -> int:
        return self.num_clean + len(self.driven_index)

    def __getstate__(self):  # workers rebuild scenes themselves instead of unpickling them
        state = dict(self.__dict__)
        state["_scenes"], state["_renderer"] = OrderedDict(), None
        return state

    def scene(self, index) -> Scene:
        """The simulated scene `index` of this split, or the replayed drive ("driven", round, episode)
        (cached, least recently used dropped first)."""
        if index in self._scenes:
            self._scenes.move_to_end(index)
            return self._scenes[index]
        start = time.perf_counter()
        if isinstance(index, tuple):
            scene = replay(self.rounds[index[1]]["episodes"][index[2]])
        else:
            scene = simulate_scene(
                self.seed, index, name=self._scene_name(index), keyframes=KEYFRAMES, crossers=self.crossers
            )
        self.timings["simulate"] += time.perf_counter() - start
        self._scenes[index] = scene
        while len(self._scenes) > self.scene_cache:
            self._scenes.popitem(last=False)
        return scene

    def locate(self, index: int) -> tuple:
        """(scene key, keyframe) of sample `index`: a clean scene index, or ("driven", round, episode)."""
        if not 0 <= index < len(self):
            raise IndexError(f"synthetic town {self.split}: index {index} out of range [0, {len(self)})")
        if index < self.num_clean:
            return divmod(int(index), KEYFRAMES)
        r, e, t = self.driven_index[index - self.num_clean]
        ticks = self.rounds[r]["episodes"][e]["ticks"]
        every, warm = (
            self.rounds[r]["episodes"][e]["plan_every"],
            self.rounds[r]["episodes"][e]["warmup_steps"],
        )
        return ("driven", r, e), (warm + int(ticks[t]["step"])) // every

    def sample_token(self, index: int) -> str:
        """The token of sample `index` without simulating or rendering it (pseudo-label resume)."""
        scene_index, frame = self.locate(index)
        if isinstance(scene_index, tuple):
            episode = self.rounds[scene_index[1]]["episodes"][scene_index[2]]
            return f"driven-{episode_key(episode)}-{frame:03d}"
        return f"{self._scene_name(scene_index)}-{frame:02d}"

    def _scene_name(self, index: int) -> str:
        return f"town-{self.split}-{index:04d}" + (f"-c{self.crossers}" if self.crossers else "")

    def __getitem__(self, index: int) -> dict:
        with single_thread():
            return self._get(index)

    def _get(self, index: int) -> dict:
        start = time.perf_counter()
        token = self.sample_token(index)
        raw = self.cache.load(token) if self.cache else None
        if raw is None:
            raw = self._build(index)
            if self.cache:
                self.cache.save(token, raw)
        sample = {k: v for k, v in raw.items() if k != "rgb_u8"}
        sample["images"] = contract.normalize_images(raw["rgb_u8"].float() / 255.0)
        if self.target_distance is not None:  # not in the cached sample: its distance is an option
            sample["target_point"] = self.target_point(index)
        if self.labeler is not None:
            t = time.perf_counter()
            sample.update(self.labeler(sample))
            self.timings["labels"] += time.perf_counter() - t
        self.timings["total"] += time.perf_counter() - start
        self.timings["samples"] += 1
        return sample

    def planning_inputs(self) -> dict[str, torch.Tensor]:
        """The non-camera inputs and the expert trajectory of every sample of the split, without
        rendering (from `annotations`): what the non-visual baselines are fitted on (`uad.baselines`).
        ego_motion [S, Q, 4, 4], ego_status [S, 6], command [S], gt_traj [S, T, 2], gt_traj_mask [S, T].
        With `target_point` also target_point [S, 2]. Simulates every scene not yet cached (about 0.3 s each)."""
        keys = ("ego_motion", "ego_status", "command", "gt_traj", "gt_traj_mask")
        if self.target_distance is not None:
            keys += ("target_point",)
        samples = [self.annotations(i) for i in range(len(self))]
        return {k: torch.stack([s[k] for s in samples]) for k in keys}

    def target_point(self, index: int) -> torch.Tensor:
        """[2] the route's target point of sample `index` (`uad.data.synthetic.target_point`)."""
        scene_index, frame = self.locate(index)
        scene = self.scene(scene_index)
        return scene_target(scene, int(scene.keyframe_steps[frame]), self.target_distance)

    def annotations(self, index: int, rasters: bool = False) -> dict:
        """The simulation-only part of a sample (no pixels): trajectory, command, status, 3D boxes, meta;
        with `rasters` also occupancy and the road boundary; with `target_point` that key."""
        out = self._annotate(index, rasters)[0]
        if self.target_distance is not None:
            out["target_point"] = self.target_point(index)
        return out

    def _annotate(self, index: int, rasters: bool):
        scene_index, frame = self.locate(index)
        scene = self.scene(scene_index)
        pose = targets.ego_pose(scene, frame)
        driven = isinstance(scene, DrivenScene)
        traj, mask = scene.label(frame) if driven else targets.trajectory(scene, frame)
        boxes = targets.actor_boxes(scene, frame, pose, self.rig.lidar_height)
        keep = targets.in_range(boxes, self.box_range)
        frames = [max(frame - self.queue_length + 1 + q, 0) for q in range(self.queue_length)]
        step = scene.keyframe_steps[frame]
        out = {
            "ego_motion": targets.ego_motion(scene, frames, frame),
            "ego_status": targets.ego_status(scene, frame, contract.EGO_STATUS_FIELDS),
            # a drive has the route's command, as the agent is handed in closed loop
            "command": (
                torch.tensor(int(scene.commands[frame]))
                if driven
                else command_from_trajectory(traj[None], mask[None])[0]
            ),
            "gt_traj": traj,
            "gt_traj_mask": mask,
            "gt_boxes_3d": {
                "boxes": torch.from_numpy(boxes[keep]).float(),
                "label": torch.from_numpy(scene.labels[keep]).long(),
                "instance": torch.from_numpy(keep).long(),
            },
            "meta": {
                "token": self.sample_token(index),
                "scene": scene.name,
                "frame": frame,
                "timestamp": 0.5 * frame,
                "split": self.split,
                "image_size": self.image_size,
                "camera_names": self.rig.names,
                "queue_frames": tuple(frames),
                "ego_pose_world": pose,
                "speed": float(scene.ego_status["speed"][step]),
                "reason": REASONS[int(scene.ego_reason[step])],
                "braking": bool(scene.ego_braking[step]),
            },
        }
        if rasters:
            out["occupancy"] = targets.occupancy(scene, frame, self.occupancy_classes)
            out["drivable_boundary"] = targets.drivable_boundary(scene, frame)
        return out, scene, frames, keep

    def _build(self, index: int) -> dict:
        self.scene(self.locate(index)[0])  # simulate first, so that its time is not counted as targets
        t0 = time.perf_counter()
        sample, scene, frames, keep = self._annotate(index, rasters=self.rasters)
        t1 = time.perf_counter()
        rendered, rows = self.render(scene, frames)
        t2 = time.perf_counter()
        sample["rgb_u8"] = torch.round(rendered.rgb * 255.0).to(torch.uint8)
        sample["lidar2img"] = self.lidar2img[None].repeat(self.queue_length, 1, 1, 1)
        sample["gt_boxes_2d"] = targets.boxes_2d(self.rig, keep, rows[-1], rendered, sample["gt_boxes_3d"])
        self.timings["render"] += t2 - t1
        self.timings["targets"] += (t1 - t0) + (time.perf_counter() - t2)
        return sample

    def render(self, scene: Scene, frames: list[int]):
        """Render keyframes of a scene: (Rendered, per frame the actor id of each actor box row)."""
        views, rows = zip(*(self.frame_scene(scene, k) for k in frames))
        if self._renderer is None:
            self._renderer = Renderer(self.rig)
        return self._renderer.render(list(views)), list(rows)

    def frame_scene(self, scene: Scene, k: int) -> tuple[FrameScene, np.ndarray]:
        """Boxes the renderer draws at keyframe k (actors in render range, then buildings) and the
        actor id of each actor row."""
        pose = targets.ego_pose(scene, k)
        actors = targets.actor_boxes(scene, k, pose, self.rig.lidar_height)
        ids = targets.in_range(actors, self.render_range)
        buildings = targets.building_boxes(scene, pose, self.rig.lidar_height)
        near = targets.in_range(buildings, BUILDING_RANGE)
        boxes = np.concatenate([actors[ids], buildings[near]])
        colours = np.concatenate([scene.colours[ids], scene.building_colours[near]])
        styles = np.concatenate([CLASS_STYLE[scene.labels[ids]], np.full(len(near), BUILDING)])
        return FrameScene(boxes, colours, styles, pose, scene.raster), ids
