"""Raw logs (docs/raw_logs.md): the town and the nuScenes fixture exported as unlabeled logs read back
as the batch their own source gives, pose interpolation, and every bad-log error with its message."""

from __future__ import annotations

import json
import shutil
import warnings

import numpy as np
import pytest
import torch

from uad.data.batch import CAMERA_NAMES
from uad.data.poses import interpolate_poses, matrix_quaternion, pose_matrices, yaw_quaternion
from uad.data.raw_log import RawLogDataset, RawLogError, RawLogMissingError
from uad.data.raw_log.export_town import export_town
from uad.data.synthetic import SyntheticTownDataset
from uad.labels import PretextLabeler
from uad.labels.bev_mask import bev_object_mask
from uad.labels.gt2d import GT2DBoxes

SIZE = (48, 80)
# keys a raw log derives itself; the others (occupancy, boundary, boxes) are ground truth it lacks
DERIVED = ("images", "lidar2img", "ego_motion", "ego_status", "command", "gt_traj", "gt_traj_mask")


def max_differences(a: dict, b: dict) -> dict[str, float]:
    return {k: float((a[k].double() - b[k].double()).abs().max()) for k in DERIVED}


@pytest.fixture(scope="module")
def town_log(tmp_path_factory):
    """Scene 0 of the town's val split, first 3 keyframes' frames, as a raw log."""
    out = tmp_path_factory.mktemp("town_logs")
    (folder,) = export_town(out, "val", [0], keyframes=3, image_size=SIZE)
    return folder


@pytest.mark.parametrize("rig", ["nuscenes", "stp3"])
def test_town_raw_log_reads_back_as_the_town(tmp_path, rig):
    (folder,) = export_town(tmp_path, "val", [0], keyframes=3, image_size=SIZE, rig=rig)
    raw = RawLogDataset(folder.parent, "val", image_size=SIZE)
    town = SyntheticTownDataset("val", None, image_size=SIZE, num_scenes={"val": 1}, rig=rig)
    assert len(raw) == 3 and raw.camera_names == town.rig.names
    for i in range(3):
        a, b = raw[i], town[i]
        assert set(a) == set(b)  # the same keys (no labeler here: no rois, bev_mask)
        for key, value in a.items():
            if isinstance(value, torch.Tensor):
                assert (value.dtype, value.shape) == (b[key].dtype, b[key].shape), key
        diff = max_differences(a, b)
        assert diff["images"] == 0.0 and diff["command"] == 0.0 and diff["gt_traj_mask"] == 0.0, diff
        assert max(diff.values()) < 1e-4, diff
        assert a["meta"]["ego_status_can_bus"] and a["meta"]["ground_truth"] is False
        assert not a["occupancy"].any() and len(a["gt_boxes_2d"]["boxes"]) == 0


@pytest.mark.parametrize("fixture", ["nuscenes_root", "nuscenes_timed_root"])
def test_nuscenes_fixture_raw_log_equals_data_nuscenes(fixture, request, tmp_path):
    """Every keyframe of both splits: the derived keys agree, and the same ROIs give the same M. With
    nuScenes' timing (cameras 2-43 ms before the LIDAR_TOP sample, keyframes 0.45 / 0.55 s apart) the
    log's keyframes.csv keeps the sample times: without it the keyframe would be CAM_FRONT's frame, 35 ms
    early, and lidar2img would differ by 13 and gt_traj by 0.25 m."""
    from uad.data.nuscenes import NuScenesDataset
    from uad.data.raw_log.export_nuscenes import export_nuscenes

    nuscenes_root = request.getfixturevalue(fixture)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        folders = export_nuscenes(nuscenes_root, "v1.0-mini", tmp_path)
    assert [f.name for f in folders] == ["scene-0061", "scene-0103", "scene-0553"]
    assert not (tmp_path / "scene-0103" / "can.csv").exists()  # no CAN bus: pose differences, as nuScenes
    rows = (tmp_path / "scene-0061" / "keyframes.csv").read_text().splitlines()
    assert rows[0] == "timestamp_us," + ",".join(CAMERA_NAMES) and len(rows) == 1 + 8
    labeler = PretextLabeler(GT2DBoxes(), bev_size=32)
    worst = dict.fromkeys(DERIVED, 0.0)
    splits = {"train": ["scene-0061", "scene-0553"], "val": ["scene-0103"]}
    for split in splits:
        nus = NuScenesDataset(nuscenes_root, "v1.0-mini", split, labeler, image_size=SIZE)
        raw = RawLogDataset(tmp_path, split, image_size=SIZE, splits=splits)
        assert len(raw) == len(nus) and raw.camera_names == nus.camera_names
        for i in range(len(nus)):
            a, b = raw[i], nus[i]
            assert (
                a["meta"]["scene"] == b["meta"]["scene"] and a["meta"]["timestamp"] == b["meta"]["timestamp"]
            )
            assert a["meta"]["ego_status_can_bus"] == b["meta"]["ego_status_can_bus"]
            diff = max_differences(a, b)
            worst = {k: max(worst[k], diff[k]) for k in DERIVED}
            mask = bev_object_mask(
                b["rois"]["boxes"], b["rois"]["cam"], a["lidar2img"][-1], labeler.grid, labeler.pillar_heights
            )
            assert torch.equal(mask, b["bev_mask"]), b["meta"]["token"]
    print(
        f"raw log vs data=nuscenes ({fixture}), max |difference| over 22 keyframes:",
        {k: f"{v:.1e}" for k, v in worst.items()},
    )
    assert worst["images"] == 0.0 and worst["command"] == 0.0 and worst["gt_traj_mask"] == 0.0
    assert worst["lidar2img"] < 1e-3 and worst["ego_motion"] < 1e-5 and worst["ego_status"] < 1e-5
    assert worst["gt_traj"] < 1e-4


def test_pose_interpolation_is_linear_and_slerp_between_poses():
    times = np.array([0.0, 1.0])
    xyz = np.array([[0.0, 0.0, 0.0], [2.0, 4.0, 0.0]])
    quat = np.stack([yaw_quaternion(0.0), yaw_quaternion(np.pi / 2)])
    mid, end = interpolate_poses(times, xyz, quat, np.array([0.25, 1.0]))
    assert np.allclose(mid[:3, 3], [0.5, 1.0, 0.0]) and np.allclose(
        mid[:3, :3], pose_matrices(xyz[0], yaw_quaternion(np.pi / 8))[0, :3, :3]
    )
    assert np.array_equal(end, pose_matrices(xyz[1], quat[1])[0])
    rot = pose_matrices(np.zeros(3), np.array([0.2, -0.5, 0.7, 0.4]))[0, :3, :3]
    assert np.allclose(pose_matrices(np.zeros(3), matrix_quaternion(rot))[0, :3, :3], rot)


def test_faster_cameras_are_thinned_to_keyframes_and_matched_within_the_tolerance(town_log, tmp_path):
    """A 10 Hz reference camera keeps every 5th frame; another camera 20 ms late still matches."""
    log = shutil.copytree(town_log, tmp_path / "logs" / town_log.name)
    front, back = log / "cameras" / "CAM_FRONT", log / "cameras" / "CAM_BACK"
    stamps = sorted(int(p.stem) for p in front.iterdir())
    for t in stamps:
        for extra in range(100_000, 500_000, 100_000):  # frames between the keyframes
            shutil.copyfile(front / f"{t}.png", front / f"{t + extra}.png")
        (back / f"{t}.png").rename(back / f"{t + 20_000}.png")
    raw = RawLogDataset(log.parent, "val", image_size=SIZE)
    assert [int(t) for t in raw.keyframes[0].times_us] == stamps
    meta = raw[1]["meta"]
    assert meta["frame_timestamps_us"][3] == stamps[1] + 20_000 and meta["timestamp"] == stamps[1] * 1e-6


# ---- bad logs: each names the file and the field, row or camera -----------------------------------


@pytest.fixture
def log(town_log, tmp_path):
    """A fresh copy of the town log to break."""
    return shutil.copytree(town_log, tmp_path / "logs" / town_log.name)


def _open(log):
    return RawLogDataset(log.parent, "val", image_size=SIZE)


def _calibration(log, edit):
    path = log / "calibration.json"
    data = json.loads(path.read_text())
    edit(data)
    path.write_text(json.dumps(data))


def test_missing_folder_and_files_are_named(log, tmp_path):
    with pytest.raises(
        RawLogMissingError, match=r"raw log: folder .*nowhere not found \(set data.dataset.root\)"
    ):
        RawLogDataset(tmp_path / "nowhere", "val", image_size=SIZE)
    with pytest.raises(RawLogMissingError, match=r"log folder\(s\) \['town-val-9999'\] not found in"):
        RawLogDataset(log.parent, "val", image_size=SIZE, splits={"val": ["town-val-9999"]})
    (log / "ego_poses.csv").unlink()
    with pytest.raises(RawLogMissingError, match=r"raw log: file .*town-val-0000/ego_poses.csv not found"):
        _open(log)
    (log / "calibration.json").unlink()
    with pytest.raises(
        RawLogMissingError, match=r"calibration file .*town-val-0000/calibration.json not found"
    ):
        RawLogDataset(log.parent, "val", image_size=SIZE, splits={"val": [log.name]})


def test_missing_field_and_column_are_named(log):
    _calibration(log, lambda d: d["cameras"][1].pop("intrinsics"))
    with pytest.raises(
        RawLogError,
        match=r"calibration.json: cameras\[1\] \(CAM_FRONT_RIGHT\): missing field\(s\) \['intrinsics'\]",
    ):
        _open(log)
    _calibration(log, lambda d: d["cameras"][1].update(intrinsics=[[1.0, 0.0], [0.0, 1.0]]))
    with pytest.raises(
        RawLogError,
        match=r"field 'cameras\[1\] \(CAM_FRONT_RIGHT\).intrinsics' must be a finite array of shape \(3, 3\)",
    ):
        _open(log)
    _calibration(log, lambda d: d["cameras"][0].update(translation=[1.0, float("nan"), 1.5]))
    with pytest.raises(
        RawLogError, match=r"field 'cameras\[0\] \(CAM_FRONT\).translation' must be a finite array"
    ):
        _open(log)
    _calibration(log, lambda d: d.pop("planning_frame"))
    with pytest.raises(RawLogError, match="calibration.json: missing field 'planning_frame'"):
        _open(log)


def test_missing_csv_column_is_named(log):
    path = log / "ego_poses.csv"
    lines = path.read_text().splitlines()
    path.write_text("\n".join(",".join(ln.split(",")[:-1]) for ln in lines) + "\n")
    with pytest.raises(RawLogError, match=r"ego_poses.csv: missing column\(s\) \['qz'\]"):
        _open(log)


def test_non_monotonic_timestamps_are_named(log):
    path = log / "ego_poses.csv"
    lines = path.read_text().splitlines()
    lines[5], lines[6] = lines[6], lines[5]
    path.write_text("\n".join(lines) + "\n")
    after, before = lines[6].split(",")[0], lines[5].split(",")[0]
    with pytest.raises(
        RawLogError,
        match=rf"ego_poses.csv: timestamps must increase strictly, but row 7 has timestamp_us {after} after {before}",
    ):
        _open(log)


def test_frame_without_a_match_names_camera_timestamp_and_tolerance(log):
    frames = sorted((log / "cameras" / "CAM_BACK").iterdir())
    stamp = int(frames[1].stem)
    frames[1].rename(frames[1].with_name(f"{stamp + 80_000}.png"))  # 80 ms late
    with pytest.raises(
        RawLogError,
        match=rf"camera CAM_BACK has no frame within the tolerance 0.05 s \(data.dataset.match_tolerance_s\) of keyframe timestamp {stamp} us; its nearest frame is {stamp + 80_000} us \(0.080 s away\)",
    ):
        _open(log)
    assert len(RawLogDataset(log.parent, "val", image_size=SIZE, match_tolerance_s=0.1)) == 3


def _keyframes_csv(log, rows, cameras: int = 6) -> None:
    """keyframes.csv listing (keyframe time, each camera's frame time) rows for the first `cameras`
    cameras of calibration.json."""
    names = [c["name"] for c in json.loads((log / "calibration.json").read_text())["cameras"]][:cameras]
    lines = [",".join(["timestamp_us", *names])] + [",".join(str(v) for v in r[: 1 + cameras]) for r in rows]
    (log / "keyframes.csv").write_text("\n".join(lines) + "\n")


def test_listed_keyframes_are_read_as_listed_and_bad_rows_are_named(log):
    """keyframes.csv: its keyframes (not the reference camera's), its frames, trajectories that step by
    them; a missing column, a frame the camera lacks and a keyframe outside the poses are named."""
    stamps = sorted(int(p.stem) for p in (log / "cameras" / "CAM_FRONT").iterdir())
    listed = [(t + 20_000, *([t] * 6)) for t in stamps[:2]]  # 20 ms after the frames, like nuScenes
    _keyframes_csv(log, listed)
    raw = _open(log)
    assert len(raw) == 2 and raw.keyframes[0].times_us.tolist() == [t + 20_000 for t in stamps[:2]]
    first, second = raw[0], raw[1]
    assert first["meta"]["timestamp"] == (stamps[0] + 20_000) * 1e-6
    assert first["gt_traj_mask"].tolist() == [1.0, 0, 0, 0, 0, 0]  # one listed keyframe after it
    assert torch.allclose(first["gt_traj"][0], second["ego_motion"][0].inverse()[:2, 3], atol=1e-4)
    _keyframes_csv(log, listed, cameras=5)
    with pytest.raises(RawLogError, match=r"keyframes.csv: missing column\(s\) \['CAM_BACK_RIGHT'\]"):
        _open(log)
    back = (*listed[1][:4], listed[1][4] + 1, *listed[1][5:])  # CAM_BACK's frame 1 us off
    _keyframes_csv(log, [listed[0], back])
    with pytest.raises(
        RawLogError,
        match=rf"keyframes.csv: row 3: column 'CAM_BACK' names frame {stamps[1] + 1}, which "
        r".*cameras/CAM_BACK does not have",
    ):
        _open(log)
    _keyframes_csv(log, [(10**15, *listed[0][1:])])  # long after the last pose
    with pytest.raises(
        RawLogError,
        match=r"keyframes.csv: row 2: keyframe timestamp_us 1000000000000000 lies outside the ego poses",
    ):
        _open(log)


def test_camera_count_mismatch_with_the_calibration_is_named(log):
    _calibration(log, lambda d: d["cameras"].pop())
    with pytest.raises(
        RawLogError,
        match=r"cameras holds 6 camera folder\(s\) .* but calibration.json calibrates 5 camera\(s\)",
    ):
        _open(log)


def test_ground_truth_detectors_and_broken_frames_are_refused(log):
    from uad.labels.simulated import SimulatedDetector

    for source, name in ((GT2DBoxes(), "gt2d"), (SimulatedDetector(), "simulated")):
        with pytest.raises(
            RawLogError, match=rf"detector={name} reads ground-truth boxes, which a raw log does not have"
        ):
            RawLogDataset(log.parent, "val", PretextLabeler(source), image_size=SIZE)
    broken = sorted((log / "cameras" / "CAM_FRONT_LEFT").iterdir())[0]
    broken.write_bytes(b"not a png")
    with pytest.raises(RawLogError, match=rf"camera frame .*{broken.name} failed to decode"):
        _open(log)[0]
