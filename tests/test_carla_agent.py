"""The CARLA leaderboard agent on sensor dicts in the leaderboard's format, with the real `carla` client
package (its types need no server) and a tiny real UAD checkpoint: sensors from the rig, the batch
contract, lidar2img against CARLA's own camera transform, the control, and the bad-config errors."""

import importlib
import math
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
import yaml
from PIL import Image

carla = pytest.importorskip(
    "carla", reason="the `carla` client package is not installed: pip install -e '.[carla]' (in '.[all]')"
)

from carla_helpers import RAW_LOG_ENTRIES, carla_compass, carla_to_gps, left_turn_plan  # noqa: E402
from train_helpers import REPO, tiny_checkpoint  # noqa: E402
from uad.carla import raw_log as carla_raw_log  # noqa: E402
from uad.carla.base_agent import AutonomousAgent  # noqa: E402
from uad.carla.sensor_rig import lidar2img  # noqa: E402
from uad.carla.uad_agent import UADLeaderboardAgent, get_entry_point  # noqa: E402
from uad.closed_loop.agents import Agent  # noqa: E402
from uad.data.batch import (  # noqa: E402
    MODEL_INPUT_KEYS,
    OPTIONAL_INPUT_KEYS,
    SAMPLE_SPEC,
    denormalize_images,
)
from uad.data.raw_log import RawLogDataset  # noqa: E402
from uad.data.raw_log.reader import read_log  # noqa: E402

AGENT_FILE = REPO / "src" / "uad" / "carla" / "uad_agent.py"


@pytest.fixture(scope="module")
def ckpt(tmp_path_factory):
    return tiny_checkpoint(tmp_path_factory.mktemp("carla") / "tiny.ckpt")


@pytest.fixture(scope="module")
def agent(ckpt):
    return UADLeaderboardAgent(ckpt)


def camera_images(agent, seed: int = 0) -> dict:
    """BGRA uint8 [H, W, 4] noise per camera at its native size (what the leaderboard's camera gives)."""
    g = np.random.default_rng(seed)
    return {
        s["id"]: g.integers(0, 256, (s["height"], s["width"], 4), dtype=np.uint8)
        for s in agent.sensors()
        if s["type"] == "sensor.camera.rgb"
    }


def sensor_dict(agent, frame: int, x: float, y: float, yaw_deg: float, speed: float, images: dict) -> dict:
    """input_data as the leaderboard builds it, for a car whose planning-frame origin (where the GNSS
    sits) is at CARLA map location (x, y) with CARLA yaw `yaw_deg` (clockwise from +x)."""
    ids = {s["type"]: s["id"] for s in agent.sensors()}
    gps = carla_to_gps(x, y)
    data = {name: (frame, image) for name, image in images.items()}
    data[ids["sensor.other.gnss"]] = (frame, np.array([gps["lat"], gps["lon"], 0.0]))
    data[ids["sensor.other.imu"]] = (frame, np.array([0.0, 0.0, 9.81, 0.0, 0.0, 0.0, carla_compass(yaw_deg)]))
    data[ids["sensor.speedometer"]] = (frame, {"speed": speed})
    return data


def test_sensors_match_the_rig_file_and_the_leaderboard_limits(agent):
    rig = yaml.safe_load((REPO / "conf" / "rig" / "stp3.yaml").read_text())  # the file, not our loader
    sensors = agent.sensors()
    cameras = [s for s in sensors if s["type"] == "sensor.camera.rgb"]
    assert [s["id"] for s in cameras] == [c["name"] for c in rig["cameras"]]
    assert len(sensors) == len(rig["cameras"]) + 3 and len({s["id"] for s in sensors}) == len(sensors)
    assert {s["type"] for s in sensors} - {"sensor.camera.rgb"} == {
        "sensor.other.imu",
        "sensor.other.gnss",
        "sensor.speedometer",
    }
    for spec, cam in zip(cameras, rig["cameras"]):
        transform = carla.Transform(
            carla.Location(x=spec["x"], y=spec["y"], z=spec["z"]),
            carla.Rotation(pitch=spec["pitch"], yaw=spec["yaw"], roll=spec["roll"]),
        )
        forward = transform.get_forward_vector()  # CARLA: x forward, y right
        a = math.radians(cam["yaw_deg"])  # the rig: counter-clockwise (left) positive
        assert (forward.x, forward.y, forward.z) == pytest.approx((math.cos(a), -math.sin(a), 0.0), abs=1e-6)
        location = transform.location
        assert (location.x, location.y, location.z) == pytest.approx((cam["x"], -cam["y"], cam["z"]))
        assert [spec["height"], spec["width"], spec["fov"]] == [*cam["native_size"], cam["fov_deg"]]
        # the leaderboard 1.0 refuses a sensor further than 3 m from the vehicle origin
        assert math.sqrt(spec["x"] ** 2 + spec["y"] ** 2 + spec["z"] ** 2) <= 3.0
    assert [s["yaw"] for s in cameras] == [0.0, -60.0, 60.0, -180.0]
    assert len(cameras) <= 4  # the leaderboard 1.0's limit of RGB cameras
    gnss = next(s for s in sensors if s["type"] == "sensor.other.gnss")
    assert (gnss["x"], gnss["y"], gnss["z"]) == (rig["lidar"]["x"], -rig["lidar"]["y"], rig["lidar"]["z"])


def test_run_step_returns_vehicle_controls_and_plans_at_2_hz(ckpt):
    agent = UADLeaderboardAgent(ckpt)
    agent.set_global_plan(left_turn_plan(), [])
    images = camera_images(agent)
    controls, plan_times, commands = [], [], []
    for i in range(24):  # 1.2 s at the leaderboard's 20 Hz, driving north at 5 m/s from 48 m
        t = 0.05 * (i + 1)
        control = agent.run_step(sensor_dict(agent, i, 0.0, -(48.0 + 5.0 * t), -90.0, 5.0, images), t)
        assert isinstance(control, carla.VehicleControl)
        controls.append((control.steer, control.throttle, control.brake))
        plan_times.append(agent.plan_time)
        commands.append(agent.last_command)
    controls = np.array(controls)
    print("steer / throttle / brake per tick:", controls.round(3).tolist())
    assert np.isfinite(controls).all()
    assert (np.abs(controls[:, 0]) <= 1).all() and ((controls[:, 1:] >= 0) & (controls[:, 1:] <= 1)).all()
    assert sorted(set(plan_times)) == pytest.approx([0.05, 0.55, 1.05])  # a plan every 0.5 s, held between
    assert commands[0] == 2 and commands[-1] == 1  # straight at 48.3 m, left from 50 m (the turn at 60 m)
    batch = agent.last_batch
    assert batch["ego_status"][0].tolist() == pytest.approx([0.0, 5.0, 0.0, 0.0, 0.0, 5.0], abs=1e-4)
    # the previous queued frame was 0.5 s = 2.5 m behind, same heading
    assert batch["ego_motion"][0, 0].numpy() == pytest.approx(
        np.array([[1, 0, 0, 0], [0, 1, 0, -2.5], [0, 0, 1, 0], [0, 0, 0, 1]]), abs=1e-3
    )
    assert torch.equal(batch["ego_motion"][0, -1], torch.eye(4))


def test_batch_satisfies_the_contract_and_lidar2img_is_carlas_camera(ckpt):
    agent = UADLeaderboardAgent(ckpt)
    images = camera_images(agent)
    agent.run_step(sensor_dict(agent, 0, 10.0, 20.0, -90.0, 0.0, images), 0.05)
    batch = agent.last_batch
    q, n, (h, w) = agent.planner.queue_length, len(agent.rig.cameras), agent.planner.image_size
    dims = {"Q": q, "N": n, "H": h, "W": w}
    assert sorted(batch) == sorted(set(MODEL_INPUT_KEYS) - set(OPTIONAL_INPUT_KEYS))
    for key, value in batch.items():
        dtype, shape = SAMPLE_SPEC[key]
        assert value.dtype == dtype, key
        assert tuple(value.shape) == (1, *(dims.get(d, d) for d in shape)), key
        assert torch.isfinite(value.float()).all(), key
    assert n == 4 and (h, w) == (64, 112)
    # images: the cameras' BGRA converted to RGB, resized, normalised (the queue repeats the first frame)
    rgb = denormalize_images(batch["images"][0, -1])  # (N, 3, H, W) in [0, 1]
    front = np.asarray(images["CAM_FRONT"][..., 2::-1], dtype=np.float64).mean((0, 1)) / 255.0
    assert rgb[0].mean((1, 2)).numpy() == pytest.approx(front, abs=0.01)
    assert torch.equal(batch["images"][0, 0], batch["images"][0, 1])
    # lidar2img: a point in the vehicle frame seen by CARLA's camera (its Transform, pinhole of its fov)
    # lands on the pixel lidar2img gives for the same point in the planning frame
    lx, _, lz = agent.rig.lidar
    g = np.random.default_rng(1)
    for k, spec in enumerate(s for s in agent.sensors() if s["type"] == "sensor.camera.rgb"):
        sensor_from_vehicle = np.array(
            carla.Transform(
                carla.Location(x=spec["x"], y=spec["y"], z=spec["z"]),
                carla.Rotation(pitch=spec["pitch"], yaw=spec["yaw"], roll=spec["roll"]),
            ).get_inverse_matrix()
        )
        f = spec["width"] / (2 * math.tan(math.radians(spec["fov"]) / 2))
        for _ in range(20):
            ahead = sensor_from_vehicle @ np.array([*g.uniform(-20, 20, 3), 1.0])
            if ahead[0] < 1.0:
                continue  # behind or too near this camera
            u = (spec["width"] / 2 + f * ahead[1] / ahead[0]) * w / spec["width"]
            v = (spec["height"] / 2 - f * ahead[2] / ahead[0]) * h / spec["height"]
            vehicle = np.linalg.inv(sensor_from_vehicle) @ ahead  # CARLA vehicle frame: x fwd, y right
            planning = np.array([vehicle[1], vehicle[0] - lx, vehicle[2] - lz, 1.0])  # x right, y fwd
            p = batch["lidar2img"][0, 0, k].double().numpy() @ planning
            assert p[:2] / p[2] == pytest.approx([u, v], abs=1e-3), spec["id"]
    # and the front point of the issue: straight ahead is CAM_FRONT's centre column
    p = batch["lidar2img"][0, 0, 0].double().numpy() @ np.array([0.0, 15.0, -2.5, 1.0])
    assert p[0] / p[2] == pytest.approx(w / 2)


def test_bad_agent_config_names_the_path_and_the_sensor(ckpt, tmp_path):
    missing = tmp_path / "no_such.ckpt"
    with pytest.raises(FileNotFoundError, match=f"ckpt_path={missing}: no such checkpoint file"):
        UADLeaderboardAgent(str(missing))
    with pytest.raises(FileNotFoundError, match=f"{tmp_path}: directory has no checkpoints/last.ckpt"):
        UADLeaderboardAgent(str(tmp_path))
    with pytest.raises(ValueError, match="--agent-config is empty"):
        UADLeaderboardAgent("")  # the leaderboard's default when the flag is left out
    # a rig with a camera the sensor dict lacks: the sensor dict is the stp3 one, the rig asks for CAM_BACK_LEFT
    rig = tmp_path / "five.yaml"
    rig.write_text(
        (REPO / "conf" / "rig" / "stp3.yaml").read_text()
        + "  - {name: CAM_BACK_LEFT, x: -1.0, y: 0.5, z: 2.3, yaw_deg: 120.0, fov_deg: 100.0, native_size: [600, 800]}\n"
    )
    config = tmp_path / "agent.yaml"
    config.write_text(f"ckpt_path: {ckpt}\nrig: {rig}\n")
    agent = UADLeaderboardAgent(str(config))
    assert agent.rig.names[-1] == "CAM_BACK_LEFT"
    stp3 = UADLeaderboardAgent(ckpt)
    data = sensor_dict(stp3, 0, 0.0, 0.0, -90.0, 0.0, camera_images(stp3))
    with pytest.raises(KeyError, match="no sensor 'CAM_BACK_LEFT'"):
        agent.run_step(data, 0.05)
    data["CAM_FRONT"] = (0, data["CAM_FRONT"][1][:300])  # a camera of the wrong size
    with pytest.raises(
        ValueError, match=r"camera 'CAM_FRONT' gave uint8 \(300, 800, 4\), expected uint8 \(600, 800, 4\)"
    ):
        stp3.run_step(data, 0.05)
    config.write_text(f"ckpt_path: {ckpt}\nrig: {tmp_path / 'none.yaml'}\n")
    with pytest.raises(FileNotFoundError, match=f"no rig file {tmp_path / 'none.yaml'}"):
        UADLeaderboardAgent(str(config))


def test_the_leaderboard_loads_the_agent_file_by_path(ckpt, monkeypatch):
    """As leaderboard_evaluator.py does: the file's folder on sys.path, import by module name,
    get_entry_point() names the class, the class is built with the agent config."""
    monkeypatch.syspath_prepend(str(AGENT_FILE.parent))
    monkeypatch.delitem(sys.modules, "uad_agent", raising=False)
    module = importlib.import_module(Path(AGENT_FILE).stem)
    try:
        cls = getattr(module, module.get_entry_point())
        assert module.get_entry_point() == get_entry_point() == "UADLeaderboardAgent"
        assert issubclass(cls, module.AutonomousAgent) and module.AutonomousAgent is AutonomousAgent
        instance = cls(ckpt)  # the base constructor calls setup(path_to_conf_file)
        assert instance.track.value == "SENSORS" and instance.planner.ckpt_path == str(Path(ckpt))
    finally:
        sys.modules.pop("uad_agent", None)


class FixedPlan(Agent):
    """A planner of the closed-loop interface with a known plan, so that the control can be checked
    against the plan (the tiny checkpoint's plans are untrained)."""

    name = "fixed"

    def __init__(self, plan):
        self.fixed = np.asarray(plan, dtype=np.float64)

    def plan(self, batch):
        return self.fixed


def test_the_held_plan_steers_the_car_back_onto_it_in_the_world_frame(ckpt, tmp_path):
    config = tmp_path / "raw_gnss.yaml"
    config.write_text(
        f"ckpt_path: {ckpt}\ngnss_gain: 1.0\n"
    )  # the pose is the GNSS fix: the car is put 1 m aside
    agent = UADLeaderboardAgent(str(config))
    straight = [(0.0, 4.0 * (k + 1)) for k in range(6)]  # 8 m/s straight ahead (0.5 s steps)
    agent.planner = FixedPlan(straight)
    images = camera_images(agent)
    # facing east (CARLA yaw 0) at rest: full throttle-side, no steer, no brake
    first = agent.run_step(sensor_dict(agent, 0, 0.0, 0.0, 0.0, 0.0, images), 0.05)
    assert first.throttle > 0.3 and first.brake == 0.0 and first.steer == pytest.approx(0.0, abs=1e-6)
    # 0.2 s later, before the next plan, the car sits 1 m left of the held plan (CARLA -y is north = left
    # of east): it steers right (+) back towards it; 1 m right of it, it steers left
    left = agent.run_step(sensor_dict(agent, 4, 1.0, -1.0, 0.0, 5.0, images), 0.25)
    right = agent.run_step(sensor_dict(agent, 5, 1.2, 1.0, 0.0, 5.0, images), 0.30)
    assert agent.plan_time == pytest.approx(0.05)  # still the first plan
    assert left.steer > 0.05 and right.steer < -0.05
    # a new plan that curves right, from a car facing north: steer right
    agent.planner = FixedPlan([(0.5 * (k + 1) ** 2, 3.0 * (k + 1)) for k in range(6)])
    turn = agent.run_step(sensor_dict(agent, 11, 5.0, 0.0, -90.0, 5.0, images), 0.55)
    assert agent.plan_time == pytest.approx(0.55) and turn.steer > 0.05


def test_ego_status_differences_speedometer_and_compass_like_the_town(ckpt):
    """Accelerating at 1 m/s^2 while turning left at 0.2 rad/s: ego_status at the second plan is what
    the town's observation gives for that motion (x right, y forward: vy = speed, ax = -speed * yaw rate)."""
    agent = UADLeaderboardAgent(ckpt)
    images = camera_images(agent)
    for i in range(11):  # the second plan at t = 0.55
        t = 0.05 * (i + 1)
        yaw_deg = -90.0 - math.degrees(0.2 * t)  # CARLA yaw is clockwise: a left turn decreases it
        agent.run_step(sensor_dict(agent, i, 0.0, -5.0 * t, yaw_deg, 5.0 + 1.0 * t, images), t)
    speed = 5.55
    expected = [
        0.0,
        speed,
        -speed * 0.2,
        1.0,
        0.2,
        speed,
    ]  # EGO_STATUS_FIELDS: vx, vy, ax, ay, yaw_rate, speed
    assert agent.last_batch["ego_status"][0].tolist() == pytest.approx(expected, abs=1e-3)
    # and the previous frame, 0.5 s ago, was turned 0.1 rad to the right of the current heading
    motion = agent.last_batch["ego_motion"][0, 0].numpy()
    assert math.atan2(motion[1, 0], motion[0, 0]) == pytest.approx(-0.1, abs=1e-4)


def test_raw_log_is_a_raw_log_that_the_data_source_reads(ckpt, tmp_path, monkeypatch):
    """4.5 s at 20 Hz driving north at 10 m/s: the recording is a raw log (docs/raw_logs.md) whose
    keyframes have the agent's calibration, poses, trajectories and ego status."""
    monkeypatch.setattr(carla_raw_log, "FLUSH_S", 1.0)  # rewrite the tables every 1 s of sim time
    config = tmp_path / "agent.yaml"
    config.write_text(f"ckpt_path: {ckpt}\nraw_log: log\n")  # relative to the YAML's folder
    agent = UADLeaderboardAgent(str(config))
    h, w = agent.rig.cameras[0].native_size
    ramp = np.linspace(0, 255, w, dtype=np.float64)[None, :].repeat(h, 0)
    images = {}
    for n, name in enumerate(agent.rig.names):  # smooth BGRA images (JPEG keeps them to a few levels)
        images[name] = np.stack(
            [ramp, 255 - ramp, np.full((h, w), 60.0 * n), np.full((h, w), 255.0)], -1
        ).astype(np.uint8)
    speed, ticks = 10.0, 90
    statuses = {}
    for i in range(ticks):  # the LiDAR (and GNSS) 2 m east, driving north from the origin
        t = 0.05 * (i + 1)
        agent.run_step(sensor_dict(agent, 100 + i, 2.0, -speed * t, -90.0, speed, images), t)
        statuses[round(t * 1e6)] = agent.last_batch["ego_status"][0].numpy()
    root = tmp_path / "log" / "000"  # the first route's log
    image_size, queue, command = agent.planner.image_size, agent.planner.queue_length, agent.last_command
    # before close (a crash): the tables of the last flush (t = 4.05 s) are there, and read
    assert read_log(root).pose_us[-1] == 4_050_000
    agent.destroy()
    log = read_log(root)
    assert sorted(p.name for p in root.iterdir()) == RAW_LOG_ENTRIES
    assert len(log.pose_us) == len(log.can_us) == ticks and log.pose_us[0] == 50_000
    assert log.frame_us["CAM_FRONT"].tolist() == [50_000 + 100_000 * k for k in range(45)]  # 10 Hz
    # ego frame = the actor origin: the LiDAR (1.3 m ahead) minus its mount, facing north
    lx = agent.rig.lidar[0]
    assert log.pose_xyz[:, :2] == pytest.approx(
        np.stack([np.full(ticks, 2.0), speed * log.pose_us * 1e-6 - lx], 1), abs=1e-3
    )
    rgb = np.asarray(Image.open(log.frame_files["CAM_BACK"][-1]), dtype=np.float64)  # (H, W, 3)
    assert rgb.shape == (h, w, 3) and np.abs(rgb - images["CAM_BACK"][..., 2::-1]).mean() < 2.0

    ds = RawLogDataset(tmp_path / "log", "train", image_size=image_size, queue_length=queue)
    assert ds.camera_names == agent.rig.names and len(ds) == 9  # keyframes at 0.05, 0.55, ..., 4.05 s
    expected = lidar2img(agent.rig, image_size)  # what the agent's batch carries
    full = 0
    for index in range(len(ds)):
        sample = ds[index]
        stamp = int(ds.keyframes[0].times_us[index])
        assert stamp == 50_000 + 500_000 * index
        for q in range(queue):
            np.testing.assert_allclose(sample["lidar2img"][q].double().numpy(), expected, atol=1e-4, rtol=0)
        assert sample["meta"]["ego_status_can_bus"]
        assert sample["ego_status"].numpy() == pytest.approx(statuses[stamp], abs=1e-4)  # [0, v, 0, 0, 0, v]
        if index:  # the previous keyframe 0.5 s = 5 m behind
            assert sample["ego_motion"][0, 1, 3].item() == pytest.approx(-5.0, abs=1e-3)
        mask = sample["gt_traj_mask"].numpy()
        steps = 0.5 * np.arange(1, 7)
        straight = np.stack([np.zeros(6), speed * steps], 1) * mask[:, None]
        assert sample["gt_traj"].numpy() == pytest.approx(straight, abs=1e-3)  # straight ahead at v t
        if mask.all():
            full += 1
            assert sample["command"].item() == command == 2  # STRAIGHT
    assert full == 3  # keyframes 0.05, 0.55, 1.05 s have the whole 3 s future (poses end at 4.5 s)
    UADLeaderboardAgent(str(config)).destroy()  # the next route, ended before two ticks: no log
    assert sorted(p.name for p in (tmp_path / "log").iterdir()) == ["000"]
