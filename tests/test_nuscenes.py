"""nuScenes source on the tiny official-layout fixture: frames, trajectories, projections, rasters.

Expected values are computed here from the fixture's scripted constants (pinhole model, scripted ego
motion), not from the code under test.
"""

from __future__ import annotations

import importlib.util
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
import torch

from nuscenes_fixture import CAR, FOCAL, IMAGE_H, IMAGE_W, ISLAND, LIDAR_XYZ, PEDESTRIAN, ego_state
from uad.classes import CLASSES
from uad.data.batch import (
    CAMERA_NAMES,
    OPTIONAL_INPUT_KEYS,
    SAMPLE_SPEC,
    collate,
    denormalize_images,
    validate_sample,
)
from uad.data.nuscenes import NuScenesDataset, official_split
from uad.geometry import LEFT, RIGHT, STRAIGHT
from uad.labels import GT2DBoxes, PretextLabeler

SIZE = (45, 80)  # half the fixture's 90 x 160 images
REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def train(nuscenes_root):
    return NuScenesDataset(nuscenes_root, "v1.0-mini", "train", image_size=SIZE, queue_length=2)


def lidar_in_frame(scene: str, t: float, t_ref: float) -> np.ndarray:
    """LiDAR origin at time t in the planning frame (x right, y forward) of time t_ref."""

    def lidar(tt):
        xy, yaw = ego_state(scene, tt)
        return xy + LIDAR_XYZ[0] * np.array([math.cos(yaw), math.sin(yaw)]), yaw

    (p, _), (p0, yaw0) = lidar(t), lidar(t_ref)
    fwd = np.array([math.cos(yaw0), math.sin(yaw0)])
    right = np.array([math.sin(yaw0), -math.cos(yaw0)])
    return np.array([(p - p0) @ right, (p - p0) @ fwd])


def test_splits_follow_the_official_tables(nuscenes_root, train):
    assert official_split("v1.0-mini", "test") == "mini_val"
    assert official_split("v1.0-trainval", "test") == "val"
    assert official_split("v1.0-test", "test") == "test"
    val = NuScenesDataset(nuscenes_root, "v1.0-mini", "val", image_size=SIZE)
    every = NuScenesDataset(nuscenes_root, "v1.0-mini", "all", image_size=SIZE)
    assert (len(train), len(val), len(every)) == (16, 6, 22)
    assert {train[i]["meta"]["scene"] for i in (0, 15)} == {"scene-0061", "scene-0553"}
    assert val[0]["meta"]["scene"] == "scene-0103" and val[0]["meta"]["official_split"] == "mini_val"


def test_forward_at_5ms_gives_the_expected_trajectory_and_ego_status(train):
    sample = train[train.locate("scene-0061", 0)]
    want = torch.tensor([[0.0, 2.5 * (t + 1)] for t in range(6)])
    assert torch.allclose(sample["gt_traj"], want, atol=1e-4)
    assert sample["gt_traj_mask"].tolist() == [1.0] * 6
    assert int(sample["command"]) == STRAIGHT
    # CAN bus vel (5, 0, 0) in the ego frame is (0, 5) in the planning frame
    assert torch.allclose(sample["ego_status"], torch.tensor([0.0, 5.0, 0.0, 0.0, 0.0, 5.0]), atol=1e-4)
    assert sample["meta"]["ego_status_can_bus"]


def test_scripted_right_turn_gives_command_right(train):
    sample = train[train.locate("scene-0553", 0)]
    want = np.stack([lidar_in_frame("scene-0553", 0.5 * (t + 1), 0.0) for t in range(6)])
    assert np.allclose(sample["gt_traj"].numpy(), want, atol=1e-3)
    assert want[-1, 0] > 2.0 and int(sample["command"]) == RIGHT != LEFT
    # yaw rate -0.3 rad/s, centripetal acceleration 1.5 m/s^2 to the right (+x)
    want_status = torch.tensor([0.0, 5.0, 1.5, 0.0, -0.3, 5.0])
    assert torch.allclose(sample["ego_status"], want_status, atol=1e-4)


def test_last_keyframes_have_masked_futures(train):
    masks = [train[train.locate("scene-0061", f)]["gt_traj_mask"].tolist() for f in (1, 5, 7)]
    assert masks == [[1.0] * 6, [1, 1, 0, 0, 0, 0], [0.0] * 6]
    last = train[train.locate("scene-0061", 7)]
    assert int(last["command"]) == STRAIGHT and not last["occupancy"].any()


def test_queue_repeats_scene_start_and_orders_oldest_first(nuscenes_root):
    ds = NuScenesDataset(nuscenes_root, "v1.0-mini", "train", image_size=SIZE, queue_length=3)
    start = ds[ds.locate("scene-0061", 0)]
    assert torch.allclose(start["ego_motion"], torch.eye(4).expand(3, 4, 4), atol=1e-5)
    assert torch.equal(start["images"][0], start["images"][2])
    later = ds[ds.locate("scene-0061", 3)]  # queue = frames 1, 2, 3
    assert torch.allclose(later["ego_motion"][0, :3, 3], torch.tensor([0.0, -5.0, 0.0]), atol=1e-4)
    assert torch.allclose(later["ego_motion"][-1], torch.eye(4), atol=1e-5)
    # the fixture's frame-k images are a uniform grey of 10 k / 255 (scene-0061)
    grey = denormalize_images(later["images"]).mean(dim=(1, 2, 3, 4))
    assert torch.allclose(grey, torch.tensor([10.0, 20.0, 30.0]) / 255, atol=2 / 255)
    # in a turn, ego_motion[0] is the inverse of where frame 2 lies in frame 0
    turn0 = ds[ds.locate("scene-0553", 0)]
    turn2 = ds[ds.locate("scene-0553", 2)]
    back = torch.linalg.inv(turn2["ego_motion"][0].double())
    assert torch.allclose(back[:2, 3].float(), turn0["gt_traj"][1], atol=1e-3)


def test_car_ahead_projects_to_the_expected_pixel_and_box(train):
    sample = train[train.locate("scene-0061", 0)]
    sx, sy = SIZE[1] / IMAGE_W, SIZE[0] / IMAGE_H
    cam_fwd, cam_down = CAR["ahead"] - (1.70 - LIDAR_XYZ[0]), 1.51 - CAR["z"]
    centre = torch.tensor([0.0, CAR["ahead"], CAR["z"] - LIDAR_XYZ[2], 1.0])
    uvd = sample["lidar2img"][-1, CAMERA_NAMES.index("CAM_FRONT")] @ centre
    want = (IMAGE_W / 2 * sx, (IMAGE_H / 2 + FOCAL * cam_down / cam_fwd) * sy)
    assert uvd[2] == pytest.approx(cam_fwd, abs=1e-4)
    assert (uvd[0] / uvd[2]).item() == pytest.approx(want[0], abs=1e-3)
    assert (uvd[1] / uvd[2]).item() == pytest.approx(want[1], abs=1e-3)
    # 2D box: the near face (l/2 closer) bounds it; its top is 4 cm above the camera, its bottom 1.46 m below
    width, length, height = CAR["size"]
    near = cam_fwd - length / 2
    half_u = FOCAL * width / 2 / near
    top, bottom = CAR["z"] + height / 2 - 1.51, 1.51 - (CAR["z"] - height / 2)
    want_box = [
        (80 - half_u) * sx,
        (45 - FOCAL * top / near) * sy,
        (80 + half_u) * sx,
        (45 + FOCAL * bottom / near) * sy,
    ]
    boxes = sample["gt_boxes_2d"]
    car = (boxes["cam"] == 0) & (boxes["label"] == CLASSES.index("car"))
    assert car.sum() == 1
    assert torch.allclose(boxes["boxes"][car][0], torch.tensor(want_box), atol=1e-3)
    assert boxes["visible"][car].item() == pytest.approx(0.9)  # visibility bin v80-100
    # 3D boxes: car and pedestrian in the planning frame, the debris (no detection class) left out
    b3 = sample["gt_boxes_3d"]
    assert sorted(CLASSES[i] for i in b3["label"].tolist()) == ["car", "pedestrian"]
    row = b3["boxes"][b3["label"] == 0][0]
    assert torch.allclose(
        row, torch.tensor([0.0, 10.0, CAR["z"] - LIDAR_XYZ[2], 4.5, 1.9, 1.5, math.pi / 2]), atol=1e-4
    )


def expected_cells(x: float, y: float, half_x: float, half_y: float) -> set[tuple[int, int]]:
    centres = -49.75 + 0.5 * np.arange(200)
    rows = np.flatnonzero(np.abs(centres - y) <= half_y + 1e-9)
    cols = np.flatnonzero(np.abs(centres - x) <= half_x + 1e-9)
    return {(int(i), int(j)) for i in rows for j in cols}


def cells(occ: torch.Tensor) -> set[tuple[int, int]]:
    return {tuple(rc) for rc in torch.nonzero(occ).tolist()}


def test_car_ahead_occupies_the_expected_cells(nuscenes_root, train):
    occ = train[train.locate("scene-0061", 0)]["occupancy"]
    width, length, _ = CAR["size"]
    for t in range(6):  # the car keeps 10 m ahead while the frame of step 0 stays put
        assert cells(occ[t]) == expected_cells(0.0, CAR["ahead"] + 2.5 * (t + 1), width / 2, length / 2)
    both = NuScenesDataset(
        nuscenes_root, "v1.0-mini", "train", image_size=SIZE, occupancy_classes="vehicle+pedestrian"
    )
    occ = both[both.locate("scene-0061", 0)]["occupancy"]
    ped = expected_cells(PEDESTRIAN["right"], 2.5, PEDESTRIAN["size"][0] / 2, PEDESTRIAN["size"][1] / 2)
    assert cells(occ[0]) == expected_cells(0.0, 12.5, width / 2, length / 2) | ped


def test_road_boundary_is_the_outline_of_the_union(train):
    boundary = train[train.locate("scene-0061", 0)]["drivable_boundary"]
    x = -49.95 + 0.1 * np.arange(1000)  # cell centres of the 0.1 m grid
    row = boundary[500].numpy()  # y = 0.05 m
    hits = x[row]
    # PIL fills edge pixels on one side (rasterize_polygons), hence the one-cell tolerance
    assert len(hits) == 2 and np.allclose(hits, [-5.0, 5.0], atol=0.16)  # the lane's inner edge x=0 is inside
    island_y = ISLAND[0] + (ISLAND[1] - ISLAND[0]) / 2 - LIDAR_XYZ[0]
    row = boundary[int((island_y + 50) / 0.1)].numpy()
    assert np.allclose(x[row], [-5.0, -ISLAND[3], -ISLAND[2], 5.0], atol=0.16)  # the hole is cut out
    assert not train[train.locate("scene-0553", 0)]["drivable_boundary"].any()  # no road there


def test_scene_without_can_bus_falls_back_to_pose_differences(nuscenes_root):
    val = NuScenesDataset(nuscenes_root, "v1.0-mini", "val", image_size=SIZE)
    sample = val[2]
    assert not sample["meta"]["ego_status_can_bus"]
    assert torch.allclose(sample["ego_status"], torch.tensor([0.0, 3.0, 0.0, 0.0, 0.0, 3.0]), atol=1e-4)


def test_batch_matches_the_contract_and_the_synthetic_source(nuscenes_root):
    labeler = PretextLabeler(GT2DBoxes(), bev_size=50, half_range=51.2)
    ds = NuScenesDataset(nuscenes_root, "v1.0-mini", "train", labeler=labeler, image_size=SIZE)
    sample = ds[0]
    validate_sample(sample, source="nuScenes fixture")
    for key, (dtype, _) in SAMPLE_SPEC.items():
        if key not in OPTIONAL_INPUT_KEYS:  # nuScenes gives no route target point
            assert sample[key].dtype == dtype, key
    assert sample["rois"]["boxes"].shape[0] >= 1 and sample["bev_mask"].any()
    meta = sample["meta"]
    assert {"token", "scene", "frame", "timestamp", "split", "image_size", "camera_names"} <= set(meta)
    assert meta["image_size"] == SIZE and tuple(meta["camera_names"]) == CAMERA_NAMES
    batch = collate([ds[0], ds[9]])
    assert batch["images"].shape == (2, 2, 6, 3, *SIZE) and len(batch["meta"]) == 2
    from uad.data.synthetic import SyntheticTownDataset

    town = SyntheticTownDataset(split="val", labeler=labeler, image_size=SIZE, num_scenes={"val": 1})[0]
    assert set(town) == set(sample)
    for key, value in sample.items():
        if isinstance(value, torch.Tensor):  # same config -> same shapes, not just the same rank
            assert (town[key].dtype, town[key].shape) == (value.dtype, value.shape), key
        elif key == "meta":
            assert {"token", "scene", "frame", "timestamp", "split", "image_size", "camera_names"} <= set(
                town[key]
            )
        else:
            assert {f: v.dtype for f, v in town[key].items()} == {f: v.dtype for f, v in value.items()}, key


def test_prepare_script_writes_the_index_atomically_and_prints_timings(nuscenes_root, tmp_path, capsys):
    spec = importlib.util.spec_from_file_location(
        "prepare_nuscenes", REPO / "scripts" / "prepare_nuscenes.py"
    )
    script = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(script)
    out = tmp_path / "index" / "mini.npz"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        script.main(["--root", str(nuscenes_root), "--version", "v1.0-mini", "--out", str(out), "--quiet"])
    printed = capsys.readouterr().out
    assert f"wrote {out}" in printed and "22 keyframes" in printed and "ms each" in printed
    assert [p.name for p in out.parent.iterdir()] == ["mini.npz"]  # no temporary file left behind
    ds = NuScenesDataset(nuscenes_root, "v1.0-mini", "val", image_size=SIZE, index_path=str(out))
    assert len(ds) == 6


def compose_nuscenes(root, *overrides, return_hydra_config=False):
    from hydra import compose, initialize_config_dir

    base = [
        "data=nuscenes",
        f"data.dataset.root={root}",
        "data.dataset.version=v1.0-mini",
        "data.num_workers=0",
    ]
    with initialize_config_dir(config_dir=str(REPO / "conf"), version_base="1.3"):
        return compose("train", overrides=[*base, *overrides], return_hydra_config=return_hydra_config)


def test_data_config_builds_every_split_with_the_labeler(nuscenes_root):
    from hydra.utils import instantiate

    cfg = compose_nuscenes(nuscenes_root, "detector=gt2d")
    factory, labeler = instantiate(cfg.data.dataset), instantiate(cfg.data.labeler)
    sizes = {split: len(factory(split=split, labeler=labeler)) for split in ("train", "val", "test")}
    assert sizes == {"train": 16, "val": 6, "test": 6}  # mini: test reads mini_val
    sample = factory(split="train", labeler=labeler)[0]
    assert list(sample["images"].shape[-2:]) == list(cfg.model.image_size)  # data follows the model size
    assert sample["bev_mask"].shape == (cfg.model.bev_size, cfg.model.bev_size) and sample["bev_mask"].any()


@pytest.mark.slow
def test_train_fast_dev_run_on_the_fixture(nuscenes_root, tmp_path):
    """`python train.py data=nuscenes data.dataset.root=<fixture> debug=fast_dev_run`, run in-process."""
    from hydra.core.hydra_config import HydraConfig
    from omegaconf import open_dict

    from uad.train import train

    overrides = [
        "detector=gt2d",
        "debug=fast_dev_run",
        "trainer=cpu",
        "model.image_size=[64,112]",
        f"hydra.run.dir={tmp_path}",
    ]
    cfg = compose_nuscenes(nuscenes_root, *overrides, return_hydra_config=True)
    HydraConfig.instance().set_config(cfg)
    with open_dict(cfg):
        cfg.paths.output_dir = str(tmp_path)
        del cfg["hydra"]
    metrics, objects = train(cfg)
    assert objects["trainer"].state.finished
    assert isinstance(objects["datamodule"].dataset("train"), NuScenesDataset)
    train_terms = {k: v for k, v in metrics.items() if k.startswith("train/")}
    assert train_terms and all(math.isfinite(v) for v in train_terms.values())
