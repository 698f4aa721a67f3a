"""A tiny nuScenes install in the official layout, written by the tests themselves.

`write_nuscenes_fixture(root)` writes the 13 tables of `<version>/`, a map mask, CAN bus pose
messages, a map expansion that `NuScenesMap` loads, 6 small JPEGs per keyframe and the LIDAR_TOP
records. Scenes (all in boston-seaport, keyframes every 0.5 s):
- scene-0061 (mini_train): straight at 5 m/s; a car 10 m ahead of the LiDAR moving with the ego, a
  pedestrian 8 m to its right, a debris object (not a detection class); a 10 m wide road with a lane
  and a traffic island (a hole) along its path.
- scene-0553 (mini_train): a right turn, 5 m/s at -0.3 rad/s.
- scene-0103 (mini_val): straight at 3 m/s, without CAN bus messages.

Every sample_data of a keyframe shares the sample's timestamp, unless `nuscenes_timing=True`: then,
as in nuScenes, a keyframe is a LIDAR_TOP sweep of a 20 Hz LiDAR (odd keyframes one sweep, 50 ms,
late: 0.55 s and 0.45 s apart), and each camera fires `CAMERA_LAG_US` before it (a camera exposes
when the spinning LiDAR sweeps across it), with its ego pose at its own time.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from PIL import Image

IMAGE_W, IMAGE_H, FOCAL = 160, 90, 126.6
LIDAR_XYZ = (0.943713, 0.0, 1.84023)  # LIDAR_TOP in the ego frame, yawed -90 deg (x right, y forward)
CAMERAS = {  # channel -> (translation in the ego frame, yaw in degrees)
    "CAM_FRONT": ((1.70, 0.0, 1.51), 0.0),
    "CAM_FRONT_RIGHT": ((1.55, -0.49, 1.49), -55.0),
    "CAM_FRONT_LEFT": ((1.52, 0.49, 1.51), 55.0),
    "CAM_BACK": ((0.03, 0.0, 1.57), 180.0),
    "CAM_BACK_LEFT": ((1.04, 0.48, 1.56), 110.0),
    "CAM_BACK_RIGHT": ((1.04, -0.48, 1.56), -110.0),
}
# with nuScenes timing: camera frame time minus the LIDAR_TOP sample time, in a real keyframe's order
CAMERA_LAG_US = {
    "CAM_FRONT": -35_000,
    "CAM_FRONT_RIGHT": -27_000,
    "CAM_FRONT_LEFT": -43_000,
    "CAM_BACK": -10_000,
    "CAM_BACK_LEFT": -2_000,
    "CAM_BACK_RIGHT": -19_000,
}
CAR = {"ahead": 10.0, "z": 0.8, "size": (1.9, 4.5, 1.5)}  # centre 10 m ahead of the LiDAR; w, l, h
PEDESTRIAN = {"right": 8.0, "z": 0.9, "size": (0.7, 0.7, 1.8)}
ROAD_HALF_WIDTH = 5.0
ISLAND = (30.0, 40.0, 2.0, 4.0)  # along-track from the scene start's ego origin, lateral (left +)
T0 = 1_531_883_530_000_000  # microseconds
SCENES = {  # name -> (start xy, start yaw, speed m/s, yaw rate rad/s, keyframes, has CAN bus)
    "scene-0061": ((600.0, 1000.0), math.radians(30.0), 5.0, 0.0, 8, True),
    "scene-0553": ((1600.0, 1000.0), math.radians(-20.0), 5.0, -0.3, 8, True),
    "scene-0103": ((2400.0, 1500.0), math.radians(100.0), 3.0, 0.0, 6, False),
}
LOCATION = "boston-seaport"
MASK_FILE = "maps/fixturemask0000000000000000000.png"
CAM_BASE = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])  # cam (right, down, fwd) -> ego


def yaw_quat(yaw: float) -> list[float]:
    return [math.cos(yaw / 2), 0.0, 0.0, math.sin(yaw / 2)]


def matrix_quat(m: np.ndarray) -> list[float]:
    """Quaternion (w, x, y, z) of a proper rotation matrix (w > 0 branch suffices for the rig)."""
    w = math.sqrt(max(1e-12, 1 + m[0, 0] + m[1, 1] + m[2, 2])) / 2
    return [w, (m[2, 1] - m[1, 2]) / (4 * w), (m[0, 2] - m[2, 0]) / (4 * w), (m[1, 0] - m[0, 1]) / (4 * w)]


def rot_z(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def ego_state(scene: str, t: float) -> tuple[np.ndarray, float]:
    """Ego origin (x, y) and yaw at time t (s) of a scripted scene."""
    (x0, y0), yaw0, v, w, _, _ = SCENES[scene]
    if abs(w) < 1e-12:
        return np.array([x0 + v * t * math.cos(yaw0), y0 + v * t * math.sin(yaw0)]), yaw0
    yaw = yaw0 + w * t
    r = v / w
    return np.array(
        [x0 + r * (math.sin(yaw) - math.sin(yaw0)), y0 - r * (math.cos(yaw) - math.cos(yaw0))]
    ), yaw


def write_nuscenes_fixture(root: Path, version: str = "v1.0-mini", nuscenes_timing: bool = False) -> Path:
    """Write the dataset under `root` and return `root` (`nuscenes_timing`: see the module doc)."""
    root = Path(root)
    t: dict[str, list] = {name: [] for name in TABLES}
    t["category"] = [
        {"token": f"cat-{i}", "name": n, "description": n, "index": i}
        for i, n in enumerate(["vehicle.car", "human.pedestrian.adult", "movable_object.debris"])
    ]
    t["attribute"] = [{"token": "attr-0", "name": "vehicle.moving", "description": "moving"}]
    t["visibility"] = [
        {"token": str(i + 1), "level": lv, "description": lv}
        for i, lv in enumerate(["v0-40", "v40-60", "v60-80", "v80-100"])
    ]
    t["log"] = [
        {
            "token": "log-0",
            "logfile": "fixture",
            "vehicle": "n015",
            "date_captured": "2018-07-18",
            "location": LOCATION,
        }
    ]
    t["map"] = [
        {"token": "map-0", "log_tokens": ["log-0"], "category": "semantic_prior", "filename": MASK_FILE}
    ]
    lidar_quat = yaw_quat(-math.pi / 2)
    sensors = {"LIDAR_TOP": ("lidar", LIDAR_XYZ, lidar_quat, [])}
    for cam, (xyz, yaw) in CAMERAS.items():
        intrinsic = [[FOCAL, 0.0, IMAGE_W / 2], [0.0, FOCAL, IMAGE_H / 2], [0.0, 0.0, 1.0]]
        sensors[cam] = ("camera", xyz, matrix_quat(rot_z(math.radians(yaw)) @ CAM_BASE), intrinsic)
    for channel, (modality, xyz, quat, intrinsic) in sensors.items():
        t["sensor"].append({"token": f"sensor-{channel}", "channel": channel, "modality": modality})
        t["calibrated_sensor"].append(
            {
                "token": f"calib-{channel}",
                "sensor_token": f"sensor-{channel}",
                "translation": list(xyz),
                "rotation": quat,
                "camera_intrinsic": intrinsic,
            }
        )
    for s, (scene, spec) in enumerate(SCENES.items()):
        _write_scene(root, t, s, scene, spec[4], nuscenes_timing)
        if spec[5]:
            _write_can_bus(root, scene, spec[4])
    _add_instances(t)
    (root / version).mkdir(parents=True, exist_ok=True)
    for name, rows in t.items():
        (root / version / f"{name}.json").write_text(json.dumps(rows))
    (root / "maps" / "expansion").mkdir(parents=True, exist_ok=True)
    Image.fromarray(np.full((100, 100), 255, dtype=np.uint8)).save(root / MASK_FILE)
    (root / "maps" / "expansion" / f"{LOCATION}.json").write_text(json.dumps(_map_expansion()))
    return root


TABLES = (
    "attribute", "calibrated_sensor", "category", "ego_pose", "instance", "log", "map",
    "sample", "sample_annotation", "sample_data", "scene", "sensor", "visibility",
)  # fmt: skip


def _write_scene(root: Path, t: dict, s: int, scene: str, count: int, nuscenes_timing: bool) -> None:
    samples = [f"{scene}-k{k}" for k in range(count)]
    t["scene"].append(
        {
            "token": f"scene-tok-{s}",
            "log_token": "log-0",
            "nbr_samples": count,
            "first_sample_token": samples[0],
            "last_sample_token": samples[-1],
            "name": scene,
            "description": "fixture",
        }
    )
    for k, token in enumerate(samples):
        late = 50_000 * (k % 2) if nuscenes_timing else 0
        stamp = T0 + s * 100_000_000 + k * 500_000 + late
        nxt = samples[k + 1] if k + 1 < count else ""
        t["sample"].append(
            {
                "token": token,
                "timestamp": stamp,
                "prev": samples[k - 1] if k else "",
                "next": nxt,
                "scene_token": f"scene-tok-{s}",
            }
        )
        xy, yaw = ego_state(scene, 0.5 * k + late * 1e-6)
        for channel in ("LIDAR_TOP", *CAMERAS):
            sd = f"{token}-{channel}"
            lag = CAMERA_LAG_US.get(channel, 0) if nuscenes_timing else 0
            at_xy, at_yaw = ego_state(scene, 0.5 * k + (late + lag) * 1e-6)
            t["ego_pose"].append(
                {
                    "token": f"pose-{sd}",
                    "timestamp": stamp + lag,
                    "rotation": yaw_quat(at_yaw),
                    "translation": [*at_xy, 0.0],
                }
            )
            cam = channel != "LIDAR_TOP"
            filename = f"samples/{channel}/{sd}.{'jpg' if cam else 'pcd.bin'}"
            t["sample_data"].append(
                {
                    "token": sd,
                    "sample_token": token,
                    "ego_pose_token": f"pose-{sd}",
                    "calibrated_sensor_token": f"calib-{channel}",
                    "timestamp": stamp + lag,
                    "fileformat": "jpg" if cam else "pcd",
                    "is_key_frame": True,
                    "height": IMAGE_H if cam else 0,
                    "width": IMAGE_W if cam else 0,
                    "filename": filename,
                    "prev": f"{samples[k - 1]}-{channel}" if k else "",
                    "next": f"{nxt}-{channel}" if nxt else "",
                }
            )
            (root / filename).parent.mkdir(parents=True, exist_ok=True)
            if cam:
                shade = (40 * s + 10 * k) % 200
                Image.fromarray(np.full((IMAGE_H, IMAGE_W, 3), shade, dtype=np.uint8)).save(
                    root / filename, quality=80
                )
            else:
                (root / filename).write_bytes(b"")
        if scene == "scene-0061":
            lidar = xy + rot_z(yaw)[:2, :2] @ np.array(LIDAR_XYZ[:2])
            fwd, right = rot_z(yaw)[:2, 0], -rot_z(yaw)[:2, 1]
            for name, cat, pos, z, size in (
                ("car", 0, lidar + CAR["ahead"] * fwd, CAR["z"], CAR["size"]),
                ("ped", 1, lidar + PEDESTRIAN["right"] * right, PEDESTRIAN["z"], PEDESTRIAN["size"]),
                ("debris", 2, lidar - 6.0 * fwd, 0.2, (0.5, 0.5, 0.4)),
            ):
                t["sample_annotation"].append(
                    {
                        "token": f"ann-{name}-{k}",
                        "sample_token": token,
                        "instance_token": f"inst-{name}",
                        "visibility_token": "4",
                        "attribute_tokens": [],
                        "translation": [*pos, z],
                        "size": list(size),
                        "rotation": yaw_quat(yaw),
                        "prev": f"ann-{name}-{k - 1}" if k else "",
                        "next": f"ann-{name}-{k + 1}" if k + 1 < count else "",
                        "num_lidar_pts": 10,
                        "num_radar_pts": 0,
                        "category": cat,
                    }
                )


def _add_instances(t: dict) -> None:
    for cat, name in ((0, "car"), (1, "ped"), (2, "debris")):
        anns = [a for a in t["sample_annotation"] if a["instance_token"] == f"inst-{name}"]
        t["instance"].append(
            {
                "token": f"inst-{name}",
                "category_token": f"cat-{cat}",
                "nbr_annotations": len(anns),
                "first_annotation_token": anns[0]["token"],
                "last_annotation_token": anns[-1]["token"],
            }
        )
    for a in t["sample_annotation"]:
        a.pop("category")


def _write_can_bus(root: Path, scene: str, count: int) -> None:
    """50 Hz `pose` messages with vel / accel / rotation_rate in the ego frame (x forward, y left)."""
    _, _, v, w, _, _ = SCENES[scene]
    s = list(SCENES).index(scene)
    messages = []
    for i in range(int(0.5 * (count - 1) * 50) + 11):
        tt = i / 50 - 0.1
        xy, yaw = ego_state(scene, tt)
        messages.append(
            {
                "utime": T0 + s * 100_000_000 + int(round(tt * 1e6)),
                "pos": [*xy, 0.0],
                "orientation": yaw_quat(yaw),
                "vel": [v, 0.0, 0.0],
                "accel": [0.0, v * w, 9.81],
                "rotation_rate": [0.0, 0.0, w],
            }
        )
    (root / "can_bus").mkdir(parents=True, exist_ok=True)
    (root / "can_bus" / f"{scene}_pose.json").write_text(json.dumps(messages))


def _map_expansion() -> dict:
    """A road along scene-0061's path (10 m wide), a lane on its left half, an island cut as a hole."""
    (x0, y0), yaw, *_ = SCENES["scene-0061"]
    fwd, left = np.array([math.cos(yaw), math.sin(yaw)]), np.array([-math.sin(yaw), math.cos(yaw)])
    nodes, polygons = [], []

    def ring(corners):
        tokens = []
        for a, b in corners:
            nodes.append(
                {
                    "token": f"node-{len(nodes)}",
                    "x": float(x0 + a * fwd[0] + b * left[0]),
                    "y": float(y0 + a * fwd[1] + b * left[1]),
                }
            )
            tokens.append(nodes[-1]["token"])
        return tokens

    def rect(a0, a1, b0, b1):
        return ring([(a0, b0), (a1, b0), (a1, b1), (a0, b1)])

    hw = ROAD_HALF_WIDTH
    polygons.append(
        {
            "token": "poly-road",
            "exterior_node_tokens": rect(-60, 120, -hw, hw),
            "holes": [{"node_tokens": rect(*ISLAND)}],
        }
    )
    polygons.append({"token": "poly-lane", "exterior_node_tokens": rect(-60, 120, -hw, 0.0), "holes": []})
    layers = {
        name: []
        for name in (
            "line",
            "drivable_area",
            "road_block",
            "ped_crossing",
            "walkway",
            "stop_line",
            "carpark_area",
            "road_divider",
            "lane_divider",
            "traffic_light",
            "lane_connector",
        )
    }
    layers["drivable_area"] = [{"token": "da-0", "polygon_tokens": ["poly-road"]}]
    return {
        "version": "1.3",
        "canvas_edge": [3000.0, 2200.0],
        "node": nodes,
        "polygon": polygons,
        **layers,
        "road_segment": [
            {
                "token": "rs-0",
                "polygon_token": "poly-road",
                "is_intersection": False,
                "drivable_area_token": "da-0",
            }
        ],
        "lane": [
            {
                "token": "lane-0",
                "polygon_token": "poly-lane",
                "lane_type": "CAR",
                "from_edge_line_token": "",
                "to_edge_line_token": "",
                "left_lane_divider_segments": [],
                "right_lane_divider_segments": [],
            }
        ],
        "arcline_path_3": {},
        "connectivity": {},
    }
