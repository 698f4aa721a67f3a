"""Each missing or broken part of a nuScenes install gives one error naming the path and the fix."""

from __future__ import annotations

import json
import math
import warnings

import pytest
import torch

from nuscenes_fixture import write_nuscenes_fixture
from uad.data.nuscenes import NuScenesDataError, NuScenesDataset
from uad.data.nuscenes.index_io import default_index_path

V = "v1.0-mini"
SIZE = (45, 80)


@pytest.fixture
def root(tmp_path):
    return write_nuscenes_fixture(tmp_path / "nuscenes")


def dataset(root, **kwargs):
    kwargs = {"build_index": True, "image_size": SIZE, **kwargs}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return NuScenesDataset(root, kwargs.pop("version", V), kwargs.pop("split", "train"), **kwargs)


def edit_table(root, name, change):
    path = root / V / f"{name}.json"
    rows = json.loads(path.read_text())
    change(rows)
    path.write_text(json.dumps(rows))


def test_missing_root_names_path_option_and_synthetic(tmp_path):
    with pytest.raises(FileNotFoundError) as err:
        NuScenesDataset(tmp_path / "nowhere", V, "train")
    assert str(tmp_path / "nowhere") in str(err.value)
    assert "data.dataset.root" in str(err.value) and "data=synthetic" in str(err.value)


def test_missing_version_folder_lists_the_versions_found(root):
    with pytest.raises(
        NuScenesDataError, match=r"v1\.0-trainval.*data\.dataset\.version.*v1\.0-mini.*data=synthetic"
    ):
        NuScenesDataset(root, "v1.0-trainval", "train")


def test_missing_table_is_named(root):
    (root / V / "sample_annotation.json").unlink()
    with pytest.raises(NuScenesDataError, match=r"table 'sample_annotation'.*sample_annotation\.json"):
        dataset(root)


def test_missing_map_mask_and_map_expansion(root):
    mask = next((root / "maps").glob("*.png"))
    mask.unlink()
    with pytest.raises(NuScenesDataError, match=rf"map mask.*{mask.name}.*data=synthetic"):
        dataset(root)
    write_nuscenes_fixture(root)
    expansion = root / "maps" / "expansion" / "boston-seaport.json"
    expansion.unlink()
    with pytest.raises(NuScenesDataError, match=r"map expansion.*boston-seaport\.json.*require_map=false"):
        dataset(root)
    with pytest.warns(UserWarning, match="no map expansion"):
        ds = NuScenesDataset(root, V, "train", image_size=SIZE, build_index=True, require_map=False)
    assert not ds[0]["drivable_boundary"].any()


def test_can_bus_folder_missing_errors_or_falls_back(root):
    for path in (root / "can_bus").iterdir():
        path.unlink()
    (root / "can_bus").rmdir()
    with pytest.raises(NuScenesDataError, match=r"CAN bus.*can_bus.*require_can_bus=false"):
        dataset(root)
    with pytest.warns(UserWarning, match="ego-pose finite differences"):
        ds = NuScenesDataset(root, V, "train", image_size=SIZE, build_index=True, require_can_bus=False)
    sample = ds[ds.locate("scene-0553", 3)]  # the turn, away from the scene's ends: central differences
    assert not sample["meta"]["ego_status_can_bus"]
    assert sample["ego_status"][1].item() == pytest.approx(5.0, abs=0.1)  # forward speed
    assert sample["ego_status"][4].item() == pytest.approx(-0.3, abs=0.01)  # yaw rate
    # an index built without the CAN bus is refused once the CAN bus is required again
    with pytest.raises(NuScenesDataError, match=r"CAN bus"):
        NuScenesDataset(root, V, "train", image_size=SIZE)


def test_scene_without_can_bus_warns_with_its_name(root):
    with pytest.warns(UserWarning, match=r"1 scene\(s\) without CAN bus.*scene-0103"):
        NuScenesDataset(root, V, "train", image_size=SIZE, build_index=True)


def test_missing_index_says_how_to_build_it(root):
    with pytest.raises(NuScenesDataError) as err:
        NuScenesDataset(root, V, "train", image_size=SIZE)
    message = str(err.value)
    assert str(default_index_path(root, V)) in message
    assert "scripts/prepare_nuscenes.py" in message and "build_index=true" in message


def test_stale_index_is_refused(root):
    dataset(root)
    edit_table(root, "sample_annotation", lambda rows: rows.pop())
    with pytest.raises(NuScenesDataError, match=r"stale.*sample_annotation.*prepare_nuscenes\.py"):
        NuScenesDataset(root, V, "train", image_size=SIZE)


def test_missing_and_corrupt_images_are_named(root):
    ds = dataset(root)
    sample = ds[ds.locate("scene-0061", 4)]
    files = sample["meta"]["image_files"]
    (root / files[3]).unlink()
    with pytest.raises(NuScenesDataError, match=rf"camera image.*{files[3]}.*samples/"):
        ds[ds.locate("scene-0061", 4)]
    (root / files[3]).write_bytes(b"not a jpeg")
    with pytest.raises(NuScenesDataError, match=rf"{files[3]} failed to decode"):
        ds[ds.locate("scene-0061", 4)]


def test_wrong_camera_count_names_sample_and_key(root):
    edit_table(
        root,
        "sample_data",
        lambda rows: rows.remove(next(r for r in rows if r["token"] == "scene-0553-k2-CAM_BACK")),
    )
    with pytest.raises(
        NuScenesDataError, match=r"sample scene-0553-k2: expected the 6 cameras.*got 5.*CAM_BACK"
    ):
        dataset(root)


def test_non_finite_calibration_names_sample_and_key(root):
    def poison(rows):
        next(r for r in rows if r["token"] == "calib-CAM_FRONT_LEFT")["camera_intrinsic"][0][0] = math.nan

    edit_table(root, "calibrated_sensor", poison)
    with pytest.raises(
        NuScenesDataError, match=r"sample scene-0061-k0 camera CAM_FRONT_LEFT.*'camera_intrinsic'"
    ):
        dataset(root)


def test_unknown_and_empty_splits(root):
    with pytest.raises(ValueError, match=r"unknown split 'nope'.*mini_train"):
        dataset(root, split="nope")
    with pytest.raises(
        NuScenesDataError, match=r"split 'train' \(official 'test'\) has no scenes.*split_map"
    ):
        dataset(root, split_map={"train": "test"})


def test_bad_options_are_named(root):
    with pytest.raises(ValueError, match=r"image_size must be \[H, W\]"):
        NuScenesDataset(root, V, "train", image_size=[90])
    with pytest.raises(ValueError, match=r"data\.dataset\.image_size"):
        NuScenesDataset(root, V, "train", image_size=None)
    with pytest.raises(ValueError, match="queue_length"):
        NuScenesDataset(root, V, "train", queue_length=0)
    with pytest.raises(ValueError, match="metric class selection"):
        NuScenesDataset(root, V, "train", occupancy_classes="cars")


def test_custom_version_name_and_index_path(tmp_path):
    root = write_nuscenes_fixture(tmp_path / "ns", version="v1.0-custom")
    index = tmp_path / "elsewhere" / "index.npz"
    ds = dataset(root, version="v1.0-custom", split="all", index_path=str(index))
    assert index.is_file() and len(ds) == 22
    assert torch.isfinite(ds[0]["lidar2img"]).all()
