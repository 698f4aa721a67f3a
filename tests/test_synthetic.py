"""The synthetic town as a data source: the batch contract, determinism across calls and DataLoader
worker counts, the on-disk cache, the labeler hook and clear errors for bad options."""

from functools import partial

import numpy as np
import pytest
import torch

from uad.data import batch as contract
from uad.data.datamodule import UADDataModule
from uad.data.synthetic import SyntheticTownDataset
from uad.labels import PretextLabeler
from uad.labels.simulated import SimulatedDetector

SMALL = dict(image_size=(40, 72), num_scenes={"train": 1, "val": 1, "test": 1})


def _assert_same(a, b, where="sample"):
    assert type(a) is type(b), where
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for k in a:
            _assert_same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b)):
            _assert_same(x, y, f"{where}[{i}]")
    elif torch.is_tensor(a):
        assert a.dtype == b.dtype and a.shape == b.shape and torch.equal(a, b), where
    else:
        assert a == b, where


@pytest.fixture(scope="module")
def labeler():
    return PretextLabeler(SimulatedDetector(seed=0), bev_size=50, half_range=51.2)


def test_full_sample_follows_the_batch_contract(labeler):
    ds = SyntheticTownDataset(split="val", labeler=labeler, **SMALL)
    sample = ds[3]
    contract.validate_sample(sample, "synthetic town")
    q, n, h, w = 2, 6, 40, 72
    assert sample["images"].shape == (q, n, 3, h, w) and sample["lidar2img"].shape == (q, n, 4, 4)
    assert sample["bev_mask"].shape == (50, 50) and sample["bev_mask"].dtype == torch.uint8
    assert set(sample["rois"]) == set(contract.ROI_SPEC)
    assert torch.equal(sample["ego_motion"][-1], torch.eye(4))
    assert sample["meta"]["camera_names"] == contract.CAMERA_NAMES and sample["meta"]["image_size"] == (h, w)
    # images are the normalised 8-bit render
    rgb = contract.denormalize_images(sample["images"])
    assert torch.allclose(rgb * 255, torch.round(rgb * 255), atol=1e-3)
    # ego status matches the trajectory: forward speed, no lateral speed
    assert float(sample["ego_status"][0]) == 0.0 and float(sample["ego_status"][5]) >= 0.0
    batch = contract.collate([sample, ds[4]])
    assert batch["images"].shape == (2, q, n, 3, h, w) and batch["command"].shape == (2,)
    assert batch["occupancy"].shape == (2, 6, 200, 200) and batch["drivable_boundary"].shape == (
        2,
        1000,
        1000,
    )
    assert isinstance(batch["rois"], list) and len(batch["rois"]) == 2


def test_history_repeats_the_first_frame_at_scene_start():
    ds = SyntheticTownDataset(split="val", queue_length=3, **SMALL)
    first = ds[0]
    assert first["meta"]["queue_frames"] == (0, 0, 0)
    assert torch.equal(first["images"][0], first["images"][2])
    assert torch.equal(first["ego_motion"][0], torch.eye(4))
    later = ds[5]
    assert later["meta"]["queue_frames"] == (3, 4, 5)
    # the older frame lies behind the current one (the ego drives forward)
    assert float(later["ego_motion"][0, 1, 3]) <= 0.0


def test_sample_is_bit_identical_across_calls_and_instances():
    a = SyntheticTownDataset(split="train", **SMALL)[17]
    b = SyntheticTownDataset(split="train", **SMALL)[17]
    _assert_same(a, b)
    other = SyntheticTownDataset(split="val", **SMALL)[17]
    assert not torch.equal(a["images"], other["images"])  # splits are different towns


@pytest.mark.slow
def test_batches_do_not_depend_on_worker_count():
    dataset = partial(SyntheticTownDataset, image_size=(24, 40), num_scenes={"train": 1, "val": 1, "test": 1})
    batches = {}
    for workers in (0, 2):
        dm = UADDataModule(dataset, batch_size=4, num_workers=workers, persistent_workers=False)
        dm.setup("validate")
        batches[workers] = list(dm.val_dataloader())
    assert len(batches[0]) == 10
    for a, b in zip(batches[0], batches[2]):
        _assert_same(a, b, "batch")


def test_disk_cache_round_trip_is_exact(tmp_path):
    fresh = SyntheticTownDataset(split="test", **SMALL)[7]
    cached = SyntheticTownDataset(split="test", cache_dir=str(tmp_path), **SMALL)
    first = cached[7]
    files = list(tmp_path.rglob("*.pt"))
    assert len(files) == 1
    again = SyntheticTownDataset(split="test", cache_dir=str(tmp_path), **SMALL)[7]  # read from disk
    _assert_same(fresh, first)
    _assert_same(fresh, again)
    files[0].write_bytes(b"not a torch file")
    with pytest.raises(RuntimeError, match="cannot read .*town-test-0000-07"):
        SyntheticTownDataset(split="test", cache_dir=str(tmp_path), **SMALL)[7]


def test_bad_options_name_the_value():
    with pytest.raises(ValueError, match="unknown split 'dev'"):
        SyntheticTownDataset(split="dev")
    with pytest.raises(ValueError, match="seeds must differ"):
        SyntheticTownDataset(seeds={"train": 1, "val": 1, "test": 2})
    with pytest.raises(ValueError, match="occupancy_classes"):
        SyntheticTownDataset(occupancy_classes="cars")
    with pytest.raises(ValueError, match="image_size"):
        SyntheticTownDataset(image_size=(0, 64))
    with pytest.raises(IndexError, match="out of range"):
        SyntheticTownDataset(**SMALL)[40]
    with pytest.raises(TypeError, match="dataset must be a callable"):
        UADDataModule(dataset="synthetic")


def test_datamodule_builds_splits_and_passes_the_labeler():
    seen = []

    def dataset(split, labeler):
        seen.append((split, labeler))
        return SyntheticTownDataset(split=split, labeler=labeler, **SMALL)

    marker = object()
    dm = UADDataModule(dataset, labeler=marker, batch_size=2, val_batch_size=3, num_workers=0)
    dm.setup("fit")
    assert seen == [("train", marker), ("val", marker)]
    assert dm.train_dataloader().batch_size == 2 and dm.val_dataloader().batch_size == 3
    dm.setup("test")
    assert seen[-1] == ("test", marker)


@pytest.mark.parametrize("bad", [-5.0, 0, True, "far"])
def test_target_point_option_names_a_bad_distance(bad):
    with pytest.raises(
        ValueError, match=r"target_point must be null \(off\) or a distance > 0 in metres, got"
    ):
        SyntheticTownDataset("val", image_size=(64, 112), num_scenes={"val": 1}, target_point=bad)


def test_target_point_lies_on_the_route_ahead_of_a_clean_sample():
    """On the expert's clean drive the target point is the route point 20 m of arc ahead."""
    ds = SyntheticTownDataset("val", image_size=(64, 112), num_scenes={"val": 1}, target_point=20.0)
    scene = ds.scene(0)
    for k in (0, 17, 33):
        point = ds.annotations(k)["target_point"].double().numpy()
        pose = ds.annotations(k)["meta"]["ego_pose_world"]
        a = pose[2] - np.pi / 2  # planning frame -> world
        world = np.array(pose[:2]) + [
            np.cos(a) * point[0] - np.sin(a) * point[1],
            np.sin(a) * point[0] + np.cos(a) * point[1],
        ]
        gap = np.sqrt(((scene.route.path.points - world) ** 2).sum(1)).min()
        assert gap < 0.05 and 18.5 < np.linalg.norm(point) <= 20.5, (k, gap, point)
    assert "target_point" not in SyntheticTownDataset(
        "val", image_size=(64, 112), num_scenes={"val": 1}
    ).annotations(0)
