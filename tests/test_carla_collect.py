"""The pure parts of the autopilot collection run (`uad.carla.collect`), with the real `carla` client
package (its Transform, Location, Rotation, Vector3D need no server) and no simulator: readings from
sensor callbacks on other threads become the leaderboard's sensor dict, which the agent's recorder
writes as a raw log that `RawLogDataset` reads back; the simulator's transform in the raw log's frames;
the seeded spawn points; the config's errors. The server loop itself is not run here (no server)."""

import math
import random
import threading
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

carla = pytest.importorskip(
    "carla", reason="the `carla` client package is not installed: pip install -e '.[carla]' (in '.[all]')"
)

from carla_helpers import RAW_LOG_ENTRIES, carla_compass, carla_to_gps  # noqa: E402
from uad import CONFIG_DIR  # noqa: E402
from uad.carla import raw_log as carla_raw_log  # noqa: E402
from uad.carla.collect_config import CollectConfig, collect_config  # noqa: E402
from uad.carla.gnss import gps_to_xy  # noqa: E402
from uad.carla.ground_truth import ego_pose, forward_speed  # noqa: E402
from uad.carla.raw_log import RawLogRecorder  # noqa: E402
from uad.carla.sensor_queue import SensorQueue, camera_array, gnss_array, imu_array  # noqa: E402
from uad.carla.sensor_rig import SPEED_ID, lidar2img, rig_sensors  # noqa: E402
from uad.carla.spawn_points import episode_spawns, spawn_order  # noqa: E402
from uad.data.poses import pose_matrices  # noqa: E402
from uad.data.raw_log import RawLogDataset  # noqa: E402
from uad.data.raw_log.reader import read_log  # noqa: E402
from uad.data.rig import load_rig  # noqa: E402


def bgra_bytes(height: int, width: int, shade: int) -> bytes:
    """A smooth BGRA frame as a camera's raw_data buffer (JPEG keeps it to a few levels)."""
    ramp = np.linspace(0, 255, width)[None, :].repeat(height, 0)
    planes = [ramp, 255 - ramp, np.full((height, width), float(shade)), np.full((height, width), 255.0)]
    return np.stack(planes, -1).astype(np.uint8).tobytes()


def test_callback_readings_become_a_raw_log_the_data_source_reads(tmp_path, monkeypatch):
    """3.5 s at 20 Hz: the car drives north at 10 m/s (CARLA yaw -90, y decreasing). Each tick the
    sensors answer from other threads in random order, with a late reading of the tick before and an
    early one of the tick after; the gathered dict (+ speedometer) and the simulator's transform go
    into the agent's recorder, and the log reads back with the car's poses, the rig and the CAN rows."""
    monkeypatch.setattr(carla_raw_log, "FLUSH_S", 1.0)
    rig = load_rig("stp3")
    specs = [s for s in rig_sensors(rig) if s["type"] != "sensor.speedometer"]
    cameras = [s for s in specs if s["type"] == "sensor.camera.rgb"]
    frames = {s["id"]: bgra_bytes(s["height"], s["width"], 60 * n) for n, s in enumerate(cameras)}
    queue = SensorQueue([s["id"] for s in specs], timeout=5.0)
    recorder = RawLogRecorder(tmp_path / "logs", rig, interval=0.1)
    speed, ticks, first = 10.0, 70, 500
    accel, gyro = carla.Vector3D(0.5, 0.2, 9.81), carla.Vector3D(0.01, 0.02, 0.03)  # CARLA's IMU axes
    rng = random.Random(0)

    def readings(frame: int, x: float, y: float) -> list:
        gps = carla_to_gps(x, y)
        out = [(c["id"], frame, camera_array(frames[c["id"]], c["height"], c["width"])) for c in cameras]
        out.append(("IMU", frame, imu_array(accel, gyro, carla_compass(-90.0))))
        out.append(("GPS", frame, gnss_array(gps["lat"], gps["lon"], 0.0)))
        return out

    for i in range(ticks):
        frame, t = first + i, 0.05 * i
        transform = carla.Transform(carla.Location(x=2.0, y=-speed * t, z=0.3), carla.Rotation(yaw=-90.0))
        lidar = transform.transform(carla.Location(x=rig.lidar[0], y=-rig.lidar[1], z=rig.lidar[2]))
        now = readings(frame, lidar.x, lidar.y)
        rng.shuffle(now)
        late = readings(frame - 1, lidar.x, lidar.y)[:2]  # a slow sensor of the tick before
        early = readings(frame + 1, lidar.x, lidar.y)[-1:]  # a fast one of the tick after

        def callbacks(batch=late + now[:3] + early + now[3:]):
            for item in batch:
                time.sleep(0.001)
                queue.put(*item)

        thread = threading.Thread(target=callbacks)
        thread.start()
        data = queue.gather(frame)
        thread.join()
        assert sorted(data) == sorted(s["id"] for s in specs) and {f for f, _ in data.values()} == {frame}
        data[SPEED_ID] = (frame, {"speed": forward_speed(carla.Vector3D(0.0, -speed, 0.0), transform)})
        recorder.write_ego(data, t, *ego_pose(transform))
    recorder.close()

    root = tmp_path / "logs" / "000"
    log = read_log(root)
    assert sorted(p.name for p in root.iterdir()) == RAW_LOG_ENTRIES
    assert log.pose_us.tolist() == [50_000 * i for i in range(ticks)]
    assert log.frame_us["CAM_FRONT"].tolist() == [100_000 * k for k in range(35)]  # 10 Hz
    # the ego frame (actor origin) 2 m east, v t north, 0.3 m up, facing north (yaw +90 deg, ccw from east)
    t = log.pose_us * 1e-6
    np.testing.assert_allclose(
        log.pose_xyz, np.stack([np.full(ticks, 2.0), speed * t, np.full(ticks, 0.3)], 1), atol=1e-4
    )
    half = math.sqrt(0.5)
    np.testing.assert_allclose(log.pose_quat, np.tile([half, 0.0, 0.0, half], (ticks, 1)), atol=1e-6)
    # CAN: forward speed; the IMU's y acceleration and x, z rates turned into the ego frame (y left)
    np.testing.assert_allclose(log.can[0], [speed, 0, 0, 0.5, -0.2, 9.81, -0.01, 0.02, -0.03], atol=1e-9)

    ds = RawLogDataset(tmp_path / "logs", "train", image_size=(64, 112), queue_length=2)
    assert ds.camera_names == rig.names and len(ds) == 7  # keyframes at 0, 0.5, ..., 3.0 s
    expected = lidar2img(rig, (64, 112))
    for index in range(len(ds)):
        sample = ds[index]
        np.testing.assert_allclose(sample["lidar2img"][-1].double().numpy(), expected, atol=1e-4, rtol=0)
        mask = sample["gt_traj_mask"].numpy()
        straight = np.stack([np.zeros(6), speed * 0.5 * np.arange(1, 7)], 1) * mask[:, None]
        assert sample["gt_traj"].numpy() == pytest.approx(straight, abs=1e-3)
        assert sample["meta"]["ego_status_can_bus"]
        # planning frame (x right, y forward): velocity (0, v), acceleration (0.2, 0.5), yaw rate -0.03
        assert sample["ego_status"].numpy() == pytest.approx([0.0, speed, 0.2, 0.5, -0.03, speed], abs=1e-4)
    # poses end at 3.45 s: only the keyframe at 0 s has its whole 3 s future, the one at 3.0 s none
    assert ds[0]["gt_traj_mask"].all() and not ds[1]["gt_traj_mask"].all() and mask.sum() == 0
    rgb = np.asarray(ds[0]["images"]).shape
    assert rgb == (2, 4, 3, 64, 112)


def test_the_simulators_transform_becomes_the_raw_logs_right_handed_pose():
    """For tilted, turned cars: a point of the car (x forward, y left, z up) through the pose lands
    where CARLA's own Transform puts it (y flipped on both sides); the planning-frame origin is where
    the agent's GNSS conversion puts the fix of that location; the speedometer reads the forward speed."""
    rig = load_rig("stp3")
    rng = np.random.default_rng(0)
    for _ in range(20):
        x, y, z, pitch, yaw, roll = rng.uniform([-200, -200, 0, -15, -180, -10], [200, 200, 20, 15, 180, 10])
        transform = carla.Transform(
            carla.Location(x=x, y=y, z=z), carla.Rotation(pitch=pitch, yaw=yaw, roll=roll)
        )
        translation, quaternion = ego_pose(transform)
        assert np.linalg.norm(quaternion) == pytest.approx(1.0)
        matrix = pose_matrices(translation[None], quaternion[None])[0]
        for p in rng.uniform(-5, 5, (5, 3)):
            world = transform.transform(carla.Location(x=p[0], y=-p[1], z=p[2]))  # CARLA: y right
            assert (matrix @ [*p, 1.0])[:3] == pytest.approx([world.x, -world.y, world.z], abs=1e-4)
        forward = transform.get_forward_vector()
        assert matrix[:3, 0] == pytest.approx([forward.x, -forward.y, forward.z], abs=1e-6)
        lidar = matrix @ [*rig.lidar, 1.0]
        at = transform.transform(carla.Location(x=rig.lidar[0], y=-rig.lidar[1], z=rig.lidar[2]))
        gps = carla_to_gps(at.x, at.y)
        assert gps_to_xy(gps["lat"], gps["lon"]) == pytest.approx(lidar[:2], abs=1e-3)  # the agent's frame
        velocity = carla.Vector3D(4.0 * forward.x, 4.0 * forward.y, 4.0 * forward.z)
        assert forward_speed(velocity, transform) == pytest.approx(4.0)
        assert forward_speed(
            carla.Vector3D(-velocity.x, -velocity.y, -velocity.z), transform
        ) == pytest.approx(-4.0)
    # CARLA yaw 30 deg (clockwise seen from above) is 30 deg to the right: yaw -30 deg in the log
    _, q = ego_pose(carla.Transform(carla.Location(), carla.Rotation(yaw=30.0)))
    assert q == pytest.approx([math.cos(math.radians(-15)), 0, 0, math.sin(math.radians(-15))], abs=1e-6)


def test_sensor_queue_names_the_silent_sensor_and_keeps_ticks_apart():
    queue = SensorQueue(["CAM_FRONT", "IMU", "GPS"], timeout=0.2)
    queue.put("CAM_FRONT", 7, "front")
    queue.put("IMU", 7, "imu")
    queue.put("GPS", 6, "old gps")  # a tick that was not gathered: dropped
    with pytest.raises(
        TimeoutError, match=r"frame 7 from sensor\(s\) \['GPS'\] within 0.2 s \(got \['CAM_FRONT', 'IMU'\]\)"
    ):
        queue.gather(7)
    queue.put("GPS", 9, "gps 9")  # early, for its own tick
    for sensor in ("CAM_FRONT", "IMU", "GPS"):
        queue.put(sensor, 8, f"{sensor} 8")
    queue.put("IMU", 9, "imu 9")
    queue.put("CAM_FRONT", 9, "front 9")
    assert queue.gather(8) == {s: (8, f"{s} 8") for s in ("CAM_FRONT", "IMU", "GPS")}
    assert queue.gather(9) == {"CAM_FRONT": (9, "front 9"), "IMU": (9, "imu 9"), "GPS": (9, "gps 9")}
    queue.put("LIDAR", 10, "?")
    with pytest.raises(KeyError, match="unknown sensor 'LIDAR'"):
        queue.gather(10)
    queue.put("IMU", 11, "dropped")
    queue.drop()
    with pytest.raises(TimeoutError, match=r"\['CAM_FRONT', 'IMU', 'GPS'\]"):
        queue.gather(11)
    with pytest.raises(ValueError, match="must be unique"):
        SensorQueue(["IMU", "IMU"])
    image = camera_array(bytes(range(24)), 2, 3)
    assert image.shape == (2, 3, 4) and image.dtype == np.uint8 and image[1, 2].tolist() == [20, 21, 22, 23]
    imu = imu_array(carla.Vector3D(1, 2, 3), carla.Vector3D(4, 5, 6), 0.5)
    assert imu.dtype == np.float64 and imu.tolist() == [1, 2, 3, 4, 5, 6, 0.5]
    assert gnss_array(1.0, 2.0, 3.0).tolist() == [1.0, 2.0, 3.0]


def test_spawn_points_are_seeded_distinct_per_episode_and_never_under_the_ego():
    order = spawn_order(50, seed=3)
    assert sorted(order) == list(range(50)) and order == spawn_order(50, seed=3) != spawn_order(50, seed=4)
    egos = [episode_spawns(order, k, 10)[0] for k in range(50)]
    assert len(set(egos)) == 50  # another place every episode
    for k in range(60):
        ego, background = episode_spawns(order, k, 10)
        assert ego == order[k % 50] and len(background) == 10 and ego not in background
    ego, background = episode_spawns(order, 0, 100)  # more cars than points: every other point
    assert len(background) == 49 and ego not in background
    with pytest.raises(ValueError, match="no spawn points"):
        spawn_order(0, 0)


def test_collect_config_file_is_the_code_default_and_bad_values_are_named():
    shipped = yaml.safe_load((Path(CONFIG_DIR) / "carla_collect.yaml").read_text())
    shipped = {k: v for k, v in shipped.items() if k not in ("defaults", "hydra")}
    assert shipped.pop("out") == "???"
    default = CollectConfig(out="logs")
    assert shipped == {k: getattr(default, k) for k in shipped} and len(shipped) == 16
    with pytest.raises(ValueError, match=r"unknown key\(s\) \['episode'\]; known: \['out', 'host'"):
        collect_config({"out": "logs", "episode": 3})
    bad = {
        "out": ("???", "out is required"),
        "port": (0, "port must be a port in 1 ... 65535, got 0"),
        "tm_port": (2001, "tm_port must differ from port 2000 and port \\+ 1"),
        "episodes": (0, "episodes must be >= 1, got 0"),
        "vehicles": (-1, "vehicles must be >= 0, got -1"),
        "walkers": (2.5, "walkers must be an integer, got 2.5"),
        "seed": (True, "seed must be an integer, got True"),
        "seconds": (0.0, "seconds must be > 0 s, got 0.0"),
        "timeout": ("soon", "timeout must be a number, got 'soon'"),
        "sensor_timeout": (float("nan"), "sensor_timeout must be > 0 s, got nan"),
        "warmup": (-1.0, "warmup must be >= 0 s, got -1.0"),
        "fixed_delta": (0.2, "fixed_delta must be <= 0.1 s"),
        "frame_interval": (0.01, "frame_interval must be >= fixed_delta \\(0.05 s\\), got 0.01"),
        "vehicle": ("walker.pedestrian.0001", "vehicle must be a vehicle blueprint id"),
        "town": ("", "town must not be empty"),
    }
    for key, (value, message) in bad.items():
        values = {"out": "logs", key: value}
        with pytest.raises(ValueError, match=f"CARLA collect config: {message}"):
            collect_config(values)
    with pytest.raises(ValueError, match="seconds must cover two ticks"):
        CollectConfig(out="logs", seconds=0.05)
