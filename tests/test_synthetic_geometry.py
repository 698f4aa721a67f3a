"""Pins the synthetic town's geometry: camera rig, projection vs rendered depth, trajectories and
commands, occupancy and the road boundary, all in the planning frame of DESIGN.md §2."""

import math

import numpy as np
import pytest
import torch

from uad.classes import CLASSES, metric_class_mask
from uad.data.synthetic import CameraRig, SyntheticTownDataset
from uad.data.synthetic.map import MapRaster
from uad.data.synthetic.projection import box_corners, image_rects
from uad.data.synthetic.render import VEHICLE, FrameScene, Renderer
from uad.data.synthetic.rig import LIDAR_HEIGHT
from uad.geometry import LEFT, RIGHT, BevGrid, metric_grid, rasterize_boxes, rasterize_polygons

SIZE = (72, 128)


@pytest.fixture(scope="module")
def town():
    return SyntheticTownDataset(split="val", image_size=SIZE, num_scenes={"train": 1, "val": 8, "test": 1})


def _flat_raster():
    return MapRaster(np.zeros((4, 4), dtype=np.uint8), np.array([-1e4, -1e4]), 1e4)


def _ray(lidar2img: np.ndarray, u: float, v: float) -> tuple[np.ndarray, np.ndarray]:
    """Camera centre and direction (LiDAR frame) of the ray through pixel position (u, v)."""
    inv = np.linalg.inv(lidar2img)
    near, far = inv @ [u * 1.0, v * 1.0, 1.0, 1.0], inv @ [u * 2.0, v * 2.0, 2.0, 1.0]
    return near[:3] - (far[:3] - near[:3]), far[:3] - near[:3]  # depth-1 step along the ray


def _slab_depth(origin, direction, box) -> float:
    """Independent float64 ray-box intersection (depth units of `direction`), inf on a miss."""
    c, s = math.cos(box[6]), math.sin(box[6])
    rot = np.array([[c, s, 0], [-s, c, 0], [0, 0, 1]])
    o, d = rot @ (origin - box[:3]), rot @ direction
    with np.errstate(divide="ignore"):
        t1, t2 = (-np.asarray(box[3:6]) / 2 - o) / d, (np.asarray(box[3:6]) / 2 - o) / d
    t_in, t_out = np.minimum(t1, t2).max(), np.maximum(t1, t2).min()
    return t_in if t_out >= t_in > 0 else math.inf


def test_cameras_cover_360_degrees_and_face_their_yaw():
    rig = CameraRig(SIZE)
    l2i = rig.lidar2img()
    for az in np.arange(0.0, 360.0, 0.5):
        p = np.array([20 * math.cos(math.radians(az)), 20 * math.sin(math.radians(az)), 0.0, 1.0])
        uvz = l2i @ p  # (6, 4)
        z = uvz[:, 2]
        u, v = uvz[:, 0] / z, uvz[:, 1] / z
        seen = (z > 0) & (u >= 0) & (u < SIZE[1]) & (v >= 0) & (v < SIZE[0])
        assert seen.any(), f"azimuth {az} deg is seen by no camera"
    # a point straight ahead of each camera lands on its principal point (level cameras, x right)
    for n, yaw in enumerate(rig.yaws):
        ahead = rig.positions[n] + 30 * np.array([-math.sin(yaw), math.cos(yaw), 0.0])
        uvz = l2i[n] @ np.append(ahead, 1.0)
        assert uvz[0] / uvz[2] == pytest.approx(SIZE[1] / 2, abs=1e-6)
        assert uvz[1] / uvz[2] == pytest.approx(SIZE[0] / 2, abs=1e-6)
    front = l2i[0] @ [3.0, 20.0, 0.0, 1.0]  # a point to the right of the road ahead: right image half
    assert front[0] / front[2] > SIZE[1] / 2


def test_rendered_car_depth_and_box_match_projection():
    rig = CameraRig(SIZE)
    car = np.array([[1.0, 18.0, -LIDAR_HEIGHT + 0.8, 4.5, 1.9, 1.6, math.pi / 2]])  # ahead, driving away
    view = FrameScene(
        car, np.array([[0.8, 0.1, 0.1]]), np.array([VEHICLE]), (0.0, 0.0, math.pi / 2), _flat_raster()
    )
    out = Renderer(rig).render([view])
    l2i = rig.lidar2img()[0]
    uvz = l2i @ np.append(car[0, :3], 1.0)
    u, v = uvz[0] / uvz[2], uvz[1] / uvz[2]
    assert out.box_index[0, 0, int(v), int(u)] == 0
    expected = _slab_depth(*_ray(l2i, int(u) + 0.5, int(v) + 0.5), car[0])
    rear_face = 18.0 - 4.5 / 2 - rig.positions[0, 1]  # the rear face is perpendicular to the optical axis
    assert float(out.depth[0, 0, int(v), int(u)]) == pytest.approx(expected, rel=1e-4)
    assert expected == pytest.approx(rear_face, rel=1e-6)
    # the silhouette's pixel bounds agree with the projected rectangle within a pixel
    rect, in_view = image_rects(box_corners(car), rig.lidar2cam(), rig.intrinsics(), SIZE)
    rows, cols = torch.nonzero(out.box_index[0, 0] == 0, as_tuple=True)
    assert in_view[0, 0] and not in_view[3, 0]  # seen by FRONT, not by BACK
    x0, y0, x1, y1 = rect[0, 0]
    assert abs(cols.min() - x0) <= 1 and abs(cols.max() + 1 - x1) <= 1
    assert abs(rows.min() - y0) <= 1 and abs(rows.max() + 1 - y1) <= 1
    assert out.visible[0][0, 0] == out.coverage[0][0, 0] == len(rows)


@pytest.mark.slow
def test_sample_boxes_land_in_their_2d_boxes_at_their_depth(town):
    sample = town[12]
    scene = town.scene(0)
    rendered, rows = town.render(scene, [12])
    boxes2d, boxes3d = sample["gt_boxes_2d"], sample["gt_boxes_3d"]
    checked = 0
    for box, cam, vis, inst in zip(boxes2d["boxes"], boxes2d["cam"], boxes2d["visible"], boxes2d["instance"]):
        box3d = boxes3d["boxes"][boxes3d["instance"] == inst][0].double().numpy()
        l2i = sample["lidar2img"][-1, cam].double().numpy()
        uvz = l2i @ np.append(box3d[:3], 1.0)
        if uvz[2] <= 0.5:
            continue
        u, v = uvz[0] / uvz[2], uvz[1] / uvz[2]
        x0, y0, x1, y1 = box.tolist()
        if 0 <= u < SIZE[1] and 0 <= v < SIZE[0]:
            assert x0 - 1e-3 <= u <= x1 + 1e-3 and y0 - 1e-3 <= v <= y1 + 1e-3
        # every pixel showing this instance lies inside its 2D box
        row = int(np.flatnonzero(rows[0] == int(inst))[0])
        ys, xs = torch.nonzero(rendered.box_index[0, cam] == row, as_tuple=True)
        if len(ys):
            assert (
                xs.min() >= x0 - 1
                and xs.max() + 1 <= x1 + 1
                and ys.min() >= y0 - 1
                and ys.max() + 1 <= y1 + 1
            )
        assert 0.0 <= float(vis) <= 1.0
        if vis > 0.5 and 0 <= u < SIZE[1] and 0 <= v < SIZE[0]:
            iu, iv = int(u), int(v)
            if rendered.box_index[0, cam, iv, iu] == row:
                expected = _slab_depth(*_ray(l2i, iu + 0.5, iv + 0.5), box3d)
                assert float(rendered.depth[0, cam, iv, iu]) == pytest.approx(expected, rel=0.05)
                assert expected <= uvz[2] + 1e-6  # the surface is in front of the box centre
                checked += 1
    assert checked >= 2


def _turn_samples(dataset, direction):
    for scene_index in range(dataset.num_scenes):
        scene = dataset.scene(scene_index)
        yaw = np.unwrap(scene.ego_yaw[scene.keyframe_steps])
        for k in range(scene.num_keyframes - 6):
            if direction * (yaw[k + 6] - yaw[k]) > math.radians(70):
                yield scene_index * 40 + k


def test_left_turn_gives_negative_x_and_command_left(town):
    left = next(_turn_samples(town, +1), None)
    right = next(_turn_samples(town, -1), None)
    assert left is not None and right is not None, "the val scenes should hold a left and a right turn"
    for index, (want, sign) in [(left, (LEFT, -1)), (right, (RIGHT, +1))]:
        ann = town.annotations(index)
        x = float(ann["gt_traj"][-1, 0])
        assert sign * x > 2.0 and int(ann["command"]) == want
        assert float(ann["gt_traj"][-1, 1]) > 0.0  # the turn still moves forward


def test_trajectory_starts_at_the_ego_and_follows_its_speed(town):
    ann = town.annotations(5)
    speed = float(ann["ego_status"][-1])
    first = ann["gt_traj"][0]
    assert float(first.norm()) == pytest.approx(0.5 * speed, abs=1.0)  # 0.5 s ahead
    last = town.annotations(39)  # the last keyframe has no future
    assert float(last["gt_traj_mask"].sum()) == 0 and float(last["gt_traj"].abs().sum()) == 0
    assert float(town.annotations(36)["gt_traj_mask"].sum()) == 3


@pytest.mark.slow
def test_occupancy_matches_future_gt_boxes():
    wide = SyntheticTownDataset(
        split="val", image_size=SIZE, queue_length=7, box_range=100.0, num_scenes={"val": 1}
    )
    k = 8
    occ = wide.annotations(k, rasters=True)["occupancy"]
    vehicle = torch.tensor(metric_class_mask("vehicle"))
    for t in range(1, 7):
        future = wide.annotations(k + t)
        to_current = torch.linalg.inv(future["ego_motion"][6 - t].double())  # frame k+t -> frame k
        boxes = future["gt_boxes_3d"]["boxes"].double()[vehicle[future["gt_boxes_3d"]["label"]]]
        xy = boxes[:, :2] @ to_current[:2, :2].T + to_current[:2, 3]
        yaw = boxes[:, 6] + torch.atan2(to_current[1, 0], to_current[0, 0])
        ref = rasterize_boxes(torch.cat([xy, boxes[:, 3:5], yaw[:, None]], 1), metric_grid())
        assert ref.any()
        mismatch = (ref ^ occ[t - 1]).sum().item()
        assert mismatch <= 0.02 * ref.sum().item(), f"step {t}: {mismatch} cells differ"
    assert (
        CLASSES.index("pedestrian")
        not in future["gt_boxes_3d"]["label"][vehicle[future["gt_boxes_3d"]["label"]]]
    )


def test_road_boundary_surrounds_the_ego(town):
    ann = town.annotations(20, rasters=True)
    boundary = ann["drivable_boundary"]
    assert boundary.shape == (1000, 1000) and boundary.dtype == torch.bool
    assert not boundary[500, 500]  # the ego stands on the road, not on its edge
    grid = BevGrid(1000, 50.0)
    scene = town.scene(0)
    from uad.data.synthetic.targets import ego_pose, to_frame

    road = rasterize_polygons([to_frame(p, ego_pose(scene, 20)) for p in scene.road_polygons], grid)
    assert road[500, 500] and (boundary <= road).all()
    # walking sideways from the ego, the first boundary cell is the kerb, 1.75 m (lane centre) + 1.75 m away
    row = boundary[500]
    right = int(torch.nonzero(row[500:])[0]) * 0.1
    left = int(torch.nonzero(row[:500].flip(0))[0]) * 0.1
    assert left + right == pytest.approx(7.0, abs=1.0)
