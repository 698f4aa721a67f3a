"""The CARLA agent's parts that need no simulator and no `carla` package: the rig as sensors and as
lidar2img, GPS and compass -> the ego frame, RoadOption -> command, the agent config file."""

import math
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest
import yaml

from carla_helpers import EARTH_RADIUS, RoadOption, carla_compass, carla_to_gps, left_turn_plan
from train_helpers import REPO
from uad import CONFIG_DIR
from uad.carla.agent_config import CarlaAgentConfig, load_agent_config
from uad.carla.global_plan import RoutePlan, road_option_command
from uad.carla.gnss import PositionFilter, compass_to_yaw, gps_to_xy
from uad.carla.sensor_rig import lidar2img
from uad.data.rig import load_rig
from uad.data.synthetic.targets import to_frame


def test_road_option_mapping_is_the_documented_table():
    expected = {
        RoadOption.VOID: 2,
        RoadOption.LEFT: 1,
        RoadOption.RIGHT: 0,
        RoadOption.STRAIGHT: 2,
        RoadOption.LANEFOLLOW: 2,
        RoadOption.CHANGELANELEFT: 1,
        RoadOption.CHANGELANERIGHT: 0,
    }
    for option, command in expected.items():
        assert road_option_command(option) == command, option  # the enum member
        assert road_option_command(option.name) == command  # its name
        assert road_option_command(int(option.value)) == command  # its value
    with pytest.raises(ValueError, match="unknown RoadOption value 7"):
        road_option_command(7)
    with pytest.raises(ValueError, match="unknown RoadOption 'UTURN'"):
        road_option_command("UTURN")


def test_gps_to_ego_frame_on_hand_built_cases():
    # one degree of longitude at the equator is 2 pi R / 360 metres east; 1e-4 deg of latitude ~11.13 m north
    assert gps_to_xy(0.0, 1.0) == pytest.approx([2 * math.pi * EARTH_RADIUS / 360, 0.0], abs=1e-6)
    assert gps_to_xy(1e-4, 0.0) == pytest.approx([0.0, 11.132], abs=1e-3)
    # CARLA map locations -> GPS -> world: east = CARLA x, north = -CARLA y, to the millimetre
    for x, y in [(0.0, 0.0), (100.0, 50.0), (-250.5, -180.25)]:
        gps = carla_to_gps(x, y)
        assert gps_to_xy(gps["lat"], gps["lon"]) == pytest.approx([x, -y], abs=1e-3)
    gps = carla_to_gps(30.0, -40.0, lat_ref=48.99, lon_ref=8.0)  # a geo-referenced map
    assert gps_to_xy(gps["lat"], gps["lon"], 48.99, 8.0) == pytest.approx([30.0, 40.0], abs=1e-3)
    # compass: north 0, east pi/2 (clockwise) -> yaw counter-clockwise from east
    assert compass_to_yaw(0.0) == pytest.approx(math.pi / 2)
    assert compass_to_yaw(math.pi / 2) == pytest.approx(0.0)
    assert compass_to_yaw(math.pi) == pytest.approx(-math.pi / 2)
    assert compass_to_yaw(carla_compass(-90.0)) == pytest.approx(math.pi / 2)  # CARLA yaw -90 faces north
    # the car at CARLA (100, 50); route points 10 m north (CARLA y 40) and 10 m east (CARLA x 110)
    car = gps_to_xy(*[carla_to_gps(100.0, 50.0)[k] for k in ("lat", "lon")])
    north = gps_to_xy(*[carla_to_gps(100.0, 40.0)[k] for k in ("lat", "lon")])
    east = gps_to_xy(*[carla_to_gps(110.0, 50.0)[k] for k in ("lat", "lon")])
    facing_north = (*car, compass_to_yaw(carla_compass(-90.0)))
    facing_east = (*car, compass_to_yaw(carla_compass(0.0)))
    assert to_frame(north, facing_north) == pytest.approx([0.0, 10.0], abs=1e-3)  # ahead
    assert to_frame(east, facing_north) == pytest.approx([10.0, 0.0], abs=1e-3)  # right
    assert to_frame(north, facing_east) == pytest.approx([-10.0, 0.0], abs=1e-3)  # left
    assert to_frame(east, facing_east) == pytest.approx([0.0, 10.0], abs=1e-3)  # ahead


def test_position_filter_follows_the_car_and_removes_the_leaderboards_gnss_noise():
    """A car drives 10 s at 8 m/s, straight then on a 20 m circle (rear axle); the GNSS sits 2.725 m
    ahead of the rear axle; fixes at 20 Hz, exact or with the leaderboard's 5e-6 deg (0.56 m) noise."""
    dt, v, d, radius = 0.05, 8.0, 2.725, 20.0
    rear, yaw, truth = np.zeros(2), math.pi / 2, []
    for i in range(200):
        turning = i >= 60
        rate = v / radius if turning else 0.0
        mid = yaw + 0.5 * rate * dt
        rear = rear + v * dt * np.array([math.cos(mid), math.sin(mid)])
        yaw += rate * dt
        truth.append((rear + d * np.array([math.cos(yaw), math.sin(yaw)]), yaw))
    sigma = 5e-6 * math.pi / 180 * EARTH_RADIUS  # metres of the noise
    rng = np.random.default_rng(0)
    for noise, bound in ((0.0, 0.005), (sigma, 0.16)):
        f = PositionFilter(gain=0.05, offset=d)
        errors, raw = [], []
        for i, (xy, yaw) in enumerate(truth):
            fix = xy + noise * rng.standard_normal(2)
            errors.append(np.linalg.norm(f.update(fix, yaw, v, i * dt) - xy))
            raw.append(np.linalg.norm(fix - xy))
        rms = float(np.sqrt(np.mean(np.square(errors[40:]))))
        print(
            f"GNSS noise {noise:.2f} m: raw fix error RMS {np.sqrt(np.mean(np.square(raw))):.3f} m, filtered {rms:.3f} m"
        )
        assert rms < bound
    assert PositionFilter(gain=1.0).update(np.array([3.0, 4.0]), 0.0, 5.0, 0.0).tolist() == [3.0, 4.0]
    with pytest.raises(ValueError, match="gain must be in"):
        PositionFilter(gain=0.0)


def test_route_command_announces_the_manoeuvre_within_the_lookahead():
    plan = RoutePlan(left_turn_plan())
    ((start, end, kind),) = plan.turns
    assert (
        kind == "left" and start == pytest.approx(60.0, abs=1e-3) and end == pytest.approx(60 + 15.7, abs=0.1)
    )
    # the car drives the route (world x east, y north, yaw from east); the command at each pose, in order
    north, west = math.pi / 2, math.pi
    drive = {  # pose (x, y, yaw) -> command
        (0.0, 10.0, north): 2,
        (0.0, 49.0, north): 2,
        (0.0, 51.0, north): 1,
        (0.0, 59.0, north): 1,
        (-2.9, 69.5, 2.4): 1,
        (-12.0, 70.0, west): 2,
    }
    assert [plan.command(pose) for pose in drive] == list(drive.values())
    # route points in the car's frame: at the start facing north, the turn's end is ahead-left
    ego = plan.in_ego_frame((0.0, 0.0, math.pi / 2))
    assert ego[75] == pytest.approx([-10.0, 70.0], abs=1e-3)  # the turn's last point
    lane_change = [(carla_to_gps(0.0, -float(i)), RoadOption.LANEFOLLOW) for i in range(20)] + [
        (carla_to_gps(3.5 * (i + 1) / 10, -20.0 - i), RoadOption.CHANGELANERIGHT) for i in range(10)
    ]
    assert RoutePlan(lane_change).command((0.0, 12.0, math.pi / 2)) == 0  # right, 8 m before the change
    # a route that comes back 4 m beside itself: a car drifting towards the return leg stays on its leg
    out = [(carla_to_gps(0.0, -float(i)), RoadOption.LANEFOLLOW) for i in range(41)]
    turn = [
        (carla_to_gps(2.0 - 2.0 * math.cos(a), -40.0 - 2.0 * math.sin(a)), RoadOption.RIGHT)
        for a in np.linspace(0.3, 2.8, 8)
    ]
    back = [(carla_to_gps(4.0, -40.0 + float(i)), RoadOption.LANEFOLLOW) for i in range(41)]
    u_turn = RoutePlan(out + turn + back)
    assert u_turn.locate(u_turn.in_ego_frame((0.0, 15.0, math.pi / 2))) == pytest.approx(15.0)
    assert u_turn.locate(u_turn.in_ego_frame((2.2, 20.0, math.pi / 2))) == pytest.approx(
        20.0
    )  # 1.8 m from the return leg


def test_rig_as_sensors_and_lidar2img_from_the_config_file(tmp_path):
    rig = load_rig("stp3")
    raw = yaml.safe_load((Path(CONFIG_DIR) / "rig" / "stp3.yaml").read_text())
    assert list(rig.names) == [c["name"] for c in raw["cameras"]]
    k = lidar2img(rig, (64, 112))  # (4, 4, 4)
    front, left, right, back = (
        rig.names.index(n) for n in ("CAM_FRONT", "CAM_FRONT_LEFT", "CAM_FRONT_RIGHT", "CAM_BACK")
    )

    def pixel(cam, xyz):
        u, v, depth, _ = k[cam] @ np.array([*xyz, 1.0])
        return u / depth, v / depth, depth

    u, v, depth = pixel(front, (0.0, 20.0, -2.5))  # on the ground 20 m ahead (the LiDAR is 2.5 m up)
    fy = (400 / math.tan(math.radians(50.0))) * 64 / 600  # native focal, scaled to the resized height
    assert u == pytest.approx(56.0) and depth == pytest.approx(20.0)  # the centre column
    assert v == pytest.approx(32.0 + fy * 2.3 / 20.0)  # the camera is 2.3 m above the ground
    a = math.radians(60.0)
    assert pixel(left, (-20 * math.sin(a), 20 * math.cos(a) + 0.0, 0.0))[0] == pytest.approx(56.0)
    assert pixel(right, (20 * math.sin(a), 20 * math.cos(a), 0.0))[0] == pytest.approx(56.0)
    assert pixel(back, (0.0, -20.0, 0.0))[0] == pytest.approx(56.0)
    assert pixel(back, (0.0, 20.0, 0.0))[2] < 0  # the front point is behind CAM_BACK
    # the horizontal FOV edge: 50 degrees off the axis lands on the image border
    b = math.radians(50.0)
    assert pixel(front, (20 * math.tan(b), 20.0, 0.0))[0] == pytest.approx(112.0)
    with pytest.raises(
        FileNotFoundError, match=r"no rig file .*nope.yaml .*named rigs: \['nuscenes', 'stp3'\]"
    ):
        load_rig("nope")
    text = (Path(CONFIG_DIR) / "rig" / "stp3.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("fov_deg: 100.0, native", "native", 1))
    with pytest.raises(
        KeyError, match=rf"rig {bad}: camera CAM_FRONT \(cameras\[0\]\) has no field\(s\) \['fov_deg'\]"
    ):
        load_rig(str(bad))
    bad.write_text(text.replace("yaw_deg: 60.0", "yaw_deg: .nan"))
    with pytest.raises(
        ValueError,
        match=rf"rig {bad}: camera CAM_FRONT_LEFT \(cameras\[1\]\) yaw_deg must be a finite number, got nan",
    ):
        load_rig(str(bad))


def test_agent_config_file_is_the_code_default_and_bad_files_name_the_problem(tmp_path):
    shipped = yaml.safe_load((Path(CONFIG_DIR) / "carla_agent.yaml").read_text())
    default = CarlaAgentConfig()
    for key, value in shipped.items():
        if key == "ckpt_path":
            assert value == "???"
        elif key == "vehicle":
            for name, v in value.items():
                assert getattr(default.vehicle, name) == pytest.approx(v, abs=1e-4), name
        elif key == "controller":
            assert value == {}
        else:
            assert getattr(default, key) == value, key
    with pytest.raises(ValueError, match="carla_agent.yaml: ckpt_path is required"):
        load_agent_config(str(Path(CONFIG_DIR) / "carla_agent.yaml"))
    missing = tmp_path / "agent.yaml"
    missing.write_text("ckpt_path: runs/none.ckpt\n")
    with pytest.raises(
        FileNotFoundError, match=f"{missing}.*{tmp_path / 'runs' / 'none.ckpt'}: no such checkpoint"
    ):
        load_agent_config(str(missing))
    missing.write_text("ckpt_path: x.ckpt\nvehicle: {wheel_base: 2.0}\n")
    with pytest.raises(ValueError, match=r"unknown key\(s\) vehicle.\['wheel_base'\]"):
        load_agent_config(str(missing))
    with pytest.raises(FileNotFoundError, match=f"{tmp_path}: directory has no checkpoints/last.ckpt"):
        load_agent_config(str(tmp_path))


def test_town05_script_checks_its_setup_and_builds_the_leaderboard_command(tmp_path):
    """scripts/carla_town05.sh without a CARLA machine: each missing piece is named; with the folders in
    place and PYTHON=echo it prints the leaderboard_evaluator.py command it would run (a dry run)."""
    script = str(REPO / "scripts" / "carla_town05.sh")
    base = {
        k: v
        for k, v in os.environ.items()
        if k not in ("CARLA_ROOT", "LEADERBOARD_ROOT", "SCENARIO_RUNNER_ROOT")
    }

    def run(*args, **env):
        return subprocess.run(["bash", script, *args], env={**base, **env}, capture_output=True, text=True)

    proc = run("run_dir", "short")
    assert proc.returncode == 2 and "CARLA_ROOT is not set" in proc.stderr
    roots = {k: str(tmp_path / k.lower()) for k in ("CARLA_ROOT", "LEADERBOARD_ROOT", "SCENARIO_RUNNER_ROOT")}
    proc = run("run_dir", "medium", **roots)
    assert proc.returncode == 2 and "must be short or long, got 'medium'" in proc.stderr
    leaderboard = tmp_path / "leaderboard_root" / "leaderboard"
    proc = run("run_dir", "long", **roots)
    assert proc.returncode == 2 and f"no file {leaderboard / 'leaderboard_evaluator.py'}" in proc.stderr
    (leaderboard / "data" / "evaluation_routes").mkdir(parents=True)
    (leaderboard / "data" / "scenarios").mkdir(parents=True)
    for name in ("leaderboard_evaluator.py", "data/evaluation_routes/routes_town05_long.xml"):
        (leaderboard / name).write_text("")
    proc = run("run_dir", "long", **roots)
    assert (
        proc.returncode == 2
        and f"no file {leaderboard / 'data/scenarios/town05_all_scenarios.json'}" in proc.stderr
    )
    (leaderboard / "data" / "scenarios" / "town05_all_scenarios.json").write_text("")
    proc = run("run_dir", "long", "--repetitions=2", PYTHON="echo", RESULTS=str(tmp_path / "r.json"), **roots)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == [
        str(leaderboard / "leaderboard_evaluator.py"),
        f"--routes={leaderboard / 'data/evaluation_routes/routes_town05_long.xml'}",
        f"--scenarios={leaderboard / 'data/scenarios/town05_all_scenarios.json'}",
        "--track=SENSORS",
        f"--agent={REPO / 'src/uad/carla/uad_agent.py'}",
        "--agent-config=run_dir",
        f"--checkpoint={tmp_path / 'r.json'}",
        "--port=2000",
        "--trafficManagerPort=8000",
        "--repetitions=2",
    ]
