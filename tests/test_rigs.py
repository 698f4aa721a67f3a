"""Any camera rig (DESIGN.md §12): the rig files, the town rendering the ST-P3 four cameras, the model,
labels and figures at N = 1, 4, 6, nuScenes read through a rig, and a 4-camera toy training run."""

from __future__ import annotations

import math

import numpy as np
import pytest
import torch
import yaml

from train_helpers import TINY, compose_cfg
from uad.data.batch import CAMERA_NAMES, validate_sample
from uad.data.rig import load_rig, rig_names
from uad.data.synthetic import CameraRig, SyntheticTownDataset
from uad.labels import PretextLabeler
from uad.labels.gt2d import GT2DBoxes
from uad.labels.simulated import SimulatedDetector

SIZE = (64, 112)
STP3 = ("CAM_FRONT", "CAM_FRONT_LEFT", "CAM_FRONT_RIGHT", "CAM_BACK")


def test_named_rigs_load_with_their_cameras():
    assert {"nuscenes", "stp3"} <= set(rig_names())
    assert load_rig("nuscenes").names == CAMERA_NAMES and load_rig("nuscenes").lidar == (0.94, 0.0, 1.84)
    stp3 = load_rig("stp3")
    assert stp3.names == STP3 and stp3.lidar == (1.3, 0.0, 2.5)
    assert [c.native_size for c in stp3.cameras] == [(600, 800)] * 4


def test_bad_rig_files_name_the_field(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"no rig file .*named rigs: .*stp3"):
        load_rig("carla9")
    data = yaml.safe_load(load_rig.__globals__["RIG_DIR"].joinpath("stp3.yaml").read_text())
    del data["cameras"][2]["fov_deg"]
    path = tmp_path / "rig.yaml"
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(
        KeyError,
        match=r"rig .*rig.yaml: camera CAM_FRONT_RIGHT \(cameras\[2\]\) has no field\(s\) \['fov_deg'\]",
    ):
        load_rig(str(path))
    with pytest.raises(KeyError, match="missing field 'lidar'"):
        load_rig({"cameras": data["cameras"]})
    # every user of a rig gets the checks of the mounts: finite, 0 < fov < 180, integer sizes
    good = yaml.safe_load(load_rig.__globals__["RIG_DIR"].joinpath("stp3.yaml").read_text())
    for field, value, message in [
        ("x", float("nan"), r"camera CAM_BACK \(cameras\[3\]\) x must be a finite number, got nan"),
        ("z", float("inf"), r"camera CAM_BACK \(cameras\[3\]\) z must be a finite number, got inf"),
        ("yaw_deg", "left", r"camera CAM_BACK \(cameras\[3\]\) yaw_deg must be a finite number, got 'left'"),
        ("fov_deg", 180.0, r"camera CAM_BACK \(cameras\[3\]\) fov_deg must be in \(0, 180\), got 180.0"),
        ("native_size", [600.5, 800], r"camera CAM_BACK \(cameras\[3\]\) native_size must be \[H, W\]"),
    ]:
        bad = yaml.safe_load(yaml.safe_dump(good))
        bad["cameras"][3][field] = value
        path.write_text(yaml.safe_dump(bad))
        with pytest.raises(ValueError, match=rf"rig {path}: {message}"):
            load_rig(str(path))
        with pytest.raises(ValueError, match=f"rig rig mapping: {message}"):
            load_rig(bad)
    bad = {**good, "lidar": {**good["lidar"], "z": float("nan")}}
    with pytest.raises(ValueError, match=r"rig rig mapping: lidar z must be a finite number, got nan"):
        load_rig(bad)
    assert load_rig(good) == load_rig("stp3")  # a mapping reads as its file


def test_town_renders_the_stp3_rig_at_its_lidar_height():
    labeler = PretextLabeler(SimulatedDetector(), bev_size=16)
    ds = SyntheticTownDataset("val", labeler, image_size=SIZE, num_scenes={"val": 1}, rig="stp3")
    sample = ds[3]
    validate_sample(sample, "town stp3")
    assert sample["images"].shape == (2, 4, 3, *SIZE) and sample["meta"]["camera_names"] == STP3
    assert int(sample["gt_boxes_2d"]["cam"].max()) < 4 and int(sample["rois"]["cam"].max()) < 4
    rig = CameraRig(SIZE, rig="stp3")
    assert rig.lidar_height == 2.5 and np.allclose(rig.positions[3], [0.0, -2.9, -0.2])
    # the ground 10 m ahead of CAM_FRONT (mounted at the LiDAR's x and y) lies 2.5 m below the LiDAR:
    # it projects to the centre column at depth 10, and the renderer's ground sits there too
    uvw = rig.lidar2img()[0] @ np.array([0.0, 10.0, -2.5, 1.0])
    u, v = uvw[0] / uvw[2], uvw[1] / uvw[2]
    assert uvw[2] == pytest.approx(10.0) and u == pytest.approx(SIZE[1] / 2)
    from uad.data.synthetic.render import Renderer

    scene = ds.scene(0)
    frame, _ = ds.frame_scene(scene, 0)
    frame.boxes = frame.boxes[:0]  # the ground alone
    frame.colours, frame.styles = frame.colours[:0], frame.styles[:0]
    depth = Renderer(rig).render([frame]).depth[0, 0]  # (H, W) of CAM_FRONT
    assert float(depth[int(v), int(u)]) == pytest.approx(10.0, rel=0.1)


def test_default_town_keeps_the_nuscenes_rig():
    ds = SyntheticTownDataset("val", None, image_size=SIZE, num_scenes={"val": 1})
    assert ds.rig.names == CAMERA_NAMES and ds.rig.lidar_height == 1.84
    assert ds.cache is None and ds.annotations(0)["meta"]["camera_names"] == CAMERA_NAMES


@pytest.mark.parametrize("cameras", [STP3, ("CAM_FRONT",)])
def test_model_and_losses_run_for_any_camera_count(cameras):
    from uad.model import UAD
    from uad.model.example_batch import example_batch, toy_config

    torch.manual_seed(0)
    model = UAD.from_dict(toy_config(augment={"rotations": [90]})).train()
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, cameras=cameras)
    assert batch["images"].shape[2] == len(cameras)
    out = model(batch)
    assert out["traj"].shape == (2, 6, 2)
    total, terms = model.loss(batch, out)
    assert math.isfinite(float(total.detach())) and all(math.isfinite(float(v)) for v in terms.values())
    total.backward()
    grads = [p.grad for p in model.bev_encoder.parameters() if p.grad is not None]
    assert grads and any(bool(g.abs().sum() > 0) for g in grads)  # the cameras reach the loss


def test_validation_names_a_camera_count_the_meta_does_not_match():
    ds = SyntheticTownDataset("val", PretextLabeler(SimulatedDetector(), bev_size=16), image_size=SIZE)
    ds.num_scenes = 1
    sample = ds[0]
    sample["meta"]["camera_names"] = STP3
    with pytest.raises(ValueError, match=r"'images' holds 6 cameras but meta\['camera_names'\] names 4"):
        validate_sample(sample, "town")


def test_nuscenes_reads_the_stp3_cameras_of_its_six(nuscenes_root):
    from uad.data.nuscenes import NuScenesDataset

    labeler = PretextLabeler(GT2DBoxes(), bev_size=16)
    six = NuScenesDataset(nuscenes_root, "v1.0-mini", "train", labeler, image_size=SIZE)[0]
    four = NuScenesDataset(nuscenes_root, "v1.0-mini", "train", labeler, image_size=SIZE, rig="stp3")[0]
    validate_sample(four, "nuScenes stp3")
    cols = [CAMERA_NAMES.index(n) for n in STP3]
    assert four["meta"]["camera_names"] == STP3
    assert torch.equal(four["images"], six["images"][:, cols]) and torch.equal(
        four["lidar2img"], six["lidar2img"][:, cols]
    )
    with pytest.raises(ValueError, match=r"names camera\(s\) \['CAM_TOP'\] that nuScenes does not have"):
        rig = {
            "lidar": {"x": 0, "y": 0, "z": 0},
            "cameras": [{**vars(load_rig("stp3").cameras[0]), "name": "CAM_TOP"}],
        }
        NuScenesDataset(nuscenes_root, "v1.0-mini", "train", labeler, image_size=SIZE, rig=rig)


def test_closed_loop_observer_senses_the_stp3_rig_as_the_dataset_renders_it():
    from uad.closed_loop.observation import Observer
    from uad.closed_loop.world import TownWorld
    from uad.data.synthetic.simulation import simulate_scene

    scene = simulate_scene(2002, 0)
    world = TownWorld(2002, 0, reactive=False)
    for _ in range(scene.keyframe_steps[0]):
        world.step_as_expert()
    observer = Observer(SIZE, queue_length=2, rig="stp3")
    observer.record(world)
    sample = SyntheticTownDataset("val", None, image_size=SIZE, num_scenes={"val": 1}, rig="stp3")[0]
    batch = observer.batch(np.zeros(6), 2)
    assert torch.equal(batch["images"][0], sample["images"]) and torch.equal(
        batch["lidar2img"][0], sample["lidar2img"]
    )


@pytest.mark.slow
def test_four_camera_synthetic_experiment_trains_and_evaluates(tmp_path):
    """`python train.py experiment=synthetic data.dataset.rig=stp3` at toy size, in-process."""
    from uad.train import train

    out = tmp_path / "run"
    overrides = ["experiment=synthetic", *TINY, "data.dataset.rig=stp3", "logger=csv"]
    overrides += [
        "baseline=[mean_trajectory]",
        "trainer.limit_train_batches=1",
        "trainer.limit_val_batches=1",
    ]
    metrics, objects = train(compose_cfg("train", overrides, out))
    batch = next(iter(objects["datamodule"].val_dataloader()))
    assert batch["images"].shape[2] == 4 and batch["meta"][0]["camera_names"] == STP3
    assert math.isfinite(metrics["train/loss"]) and math.isfinite(metrics["eval/noavg/l2_avg"])
    assert (out / "tables.md").is_file() and "NoAvg" in (out / "tables.md").read_text()
    # closed loop drives the checkpoint with the rig it was trained with (from its run's config)
    from uad.closed_loop.agents.uad import UADAgent
    from uad.closed_loop.observation import Observer, ego_status
    from uad.closed_loop.world import TownWorld

    agent = UADAgent(str(out / "checkpoints" / "last.ckpt"))
    assert agent.rig == "stp3"
    observer, world = Observer(agent.image_size, agent.queue_length, rig=agent.rig), TownWorld(2002, 0)
    observer.record(world)
    plan = agent.plan(observer.batch(ego_status(world.ego_speed, world.ego_accel, world.ego_yaw_rate), 2))
    assert observer.last_rgb.shape == (4, 3, *SIZE) and plan.shape == (6, 2) and np.isfinite(plan).all()
    print(
        f"4-camera toy run: train/loss {metrics['train/loss']:.4f}, eval L2 avg {metrics['eval/noavg/l2_avg']:.3f} m"
    )
