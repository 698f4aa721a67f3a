"""Closed loop, the town-independent parts: scoring, the bicycle model, the controller, box overlap,
the route command (DESIGN.md §11)."""

import math
import re

import numpy as np
import pytest
from omegaconf import OmegaConf

from train_helpers import REPO, run_script
from uad import CONFIG_DIR
from uad.closed_loop import (
    PENALTIES,
    BicycleModel,
    ClosedLoopConfig,
    Control,
    RouteResult,
    TrajectoryController,
    VehicleConfig,
    route_score,
    summarize,
)
from uad.closed_loop.collision import boxes_overlap
from uad.closed_loop.command import route_command
from uad.closed_loop.controller import planned_speed
from uad.closed_loop.routes import RouteSetConfig
from uad.closed_loop.score import Infraction
from uad.closed_loop.situations import departs, extrapolate
from uad.closed_loop.tracking import track_reference
from uad.geometry import LEFT, RIGHT, STRAIGHT


def _hit(kind, t=1.0):
    return Infraction(kind, t, 0.0, 0.0, 3, "car")


def test_penalties_are_the_leaderboard_1_0_values():
    assert PENALTIES == {
        "collision_pedestrian": 0.50,
        "collision_vehicle": 0.60,
        "collision_static": 0.65,
        "red_light": 0.70,
        "stop_sign": 0.80,
    }


def test_route_score_multiplies_penalties_and_outside_lanes_reduces_rc():
    hits = [
        _hit("collision_pedestrian"),
        _hit("collision_vehicle"),
        _hit("collision_static"),
        _hit("blocked"),
    ]
    s = route_score(length=200.0, progress=100.0, outside=20.0, infractions=hits, completed=False)
    assert s["rc"] == pytest.approx(50.0)
    assert s["penalty"] == pytest.approx(0.5 * 0.6 * 0.65)  # route ends carry no penalty
    assert s["outside_share"] == pytest.approx(0.2)  # of the route driven so far (leaderboard code)
    # RC x (1 - outside / driven) = 100 (driven - outside) / length: the leaderboard's "not counted towards RC"
    assert s["rc_in_lanes"] == pytest.approx(100.0 * (100.0 - 20.0) / 200.0)
    assert s["ds"] == pytest.approx(40.0 * 0.195)
    clean = route_score(200.0, 199.6, 0.0, [_hit("outside_route_lanes")], completed=True)
    assert clean["rc"] == 100.0 and clean["ds"] == 100.0  # an outside episode costs only its distance
    assert route_score(200.0, 0.0, 0.0, [], False)["ds"] == 0.0
    with pytest.raises(ValueError, match="route length"):
        route_score(0.0, 0.0, 0.0, [], False)


def test_summary_means_routes_and_counts_infractions_per_km():
    a = RouteResult(
        "r1", "x", 500.0, 500.0, 0.0, "completed", 60.0, [_hit("collision_vehicle")], {"total": 2.0}
    )
    b = RouteResult(
        "r2", "x", 500.0, 250.0, 50.0, "blocked", 90.0, [_hit("collision_pedestrian")], {"total": 3.0}
    )
    s = summarize([a, b])
    assert s["ds"] == pytest.approx((100 * 0.6 + 50 * 0.5 * 0.8) / 2)
    assert s["rc"] == pytest.approx(75.0)
    assert s["km"] == pytest.approx(0.75)
    assert s["per_km"]["collision_vehicle"] == pytest.approx(1 / 0.75)
    assert s["ends"] == {"completed": 1, "blocked": 1, "timeout": 0, "route_deviation": 0}
    assert s["sim_s"] == 150.0 and s["wall_s"] == 5.0


def test_bicycle_model_limits_steering_acceleration_and_never_reverses():
    cfg = VehicleConfig()
    model = BicycleModel(cfg)
    s = model.state_at_origin(0.0, 0.0, math.pi / 2, 5.0)
    assert model.origin_pose(s) == pytest.approx((0.0, 0.0, math.pi / 2))
    s1 = model.step(s, Control(steer=1.0, throttle=1.0), 0.1)
    assert s1.wheel == pytest.approx(-cfg.max_steer_rate * 0.1)  # rate-limited, steer +1 = right = clockwise
    assert s1.speed == pytest.approx(5.0 + cfg.max_accel * 0.1) and s1.yaw < math.pi / 2
    for _ in range(100):  # full right lock at constant speed: a circle of radius wheelbase / tan(max_steer)
        s = model.step(s, Control(steer=1.0), 0.1)
    assert s.yaw_rate == pytest.approx(-s.speed * math.tan(cfg.max_steer) / cfg.wheelbase, rel=1e-6)
    stop = model.step(model.state_at_origin(0, 0, 0, 0.5), Control(throttle=1.0, brake=1.0), 0.1)
    assert stop.speed == 0.0 and stop.accel == pytest.approx(-5.0)  # brake wins, no reverse
    with pytest.raises(ValueError, match="max_steer"):
        VehicleConfig(max_steer=2.0)


@pytest.mark.parametrize("stop", [False, True])
def test_controller_tracks_a_trajectory_on_the_bicycle_model(stop):
    """Plans of 6 x 0.5 s from a reference, replanned at 2 Hz, controlled at 10 Hz: the car stays
    within 0.6 m of the path (pure pursuit cuts a 15 m arc at 9 m/s a little) and within 1.0 m of
    where the reference is at each time, and a stop plan stops it within 0.5 m and holds it."""
    result = track_reference(stop)
    assert result["cross_track"] < 0.6 and result["position"] < 1.0
    if stop:
        assert result["final_speed"] == 0.0 and result["final_position"] < 0.5
    else:
        assert result["final_speed"] == pytest.approx(9.0, abs=0.1) and result["final_position"] < 0.1


@pytest.mark.slow
def test_controller_tracking_script_prints_what_the_test_bounds():
    """docs/closed_loop.md quotes this script's table: it prints `track_reference`'s figures."""
    result = run_script(["scripts/controller_tracking.py"], REPO)
    assert result.returncode == 0, result.stderr[-3000:]
    for stop, label in ((False, "speed-up and left arc"), (True, "same, then a stop")):
        r = track_reference(stop)
        row = f"| {label} | {r['cross_track']:.2f} | {r['position']:.2f} | {r['final_position']:.2f} | {r['final_speed']:.2f} |"
        assert row in result.stdout, result.stdout


def test_controller_brakes_on_a_stop_plan_and_steers_towards_the_plan():
    controller = TrajectoryController()
    stop = controller.step(np.zeros((6, 2)), speed=3.0, dt=0.1)
    assert (stop.throttle, stop.brake, stop.steer) == (0.0, 1.0, 0.0)
    ahead = np.stack([np.zeros(6), 5.0 * np.arange(1, 7)], 1)  # 10 m/s straight ahead
    go = controller.step(ahead, speed=5.0, dt=0.1)
    assert go.throttle > 0 and go.brake == 0 and go.steer == pytest.approx(0.0, abs=1e-9)
    right = controller.step(ahead + np.array([3.0, 0.0]), speed=10.0, dt=0.1)
    left = controller.step(ahead - np.array([3.0, 0.0]), speed=10.0, dt=0.1)
    assert right.steer > 0 > left.steer  # CARLA sign: + is right
    assert planned_speed(np.concatenate([[[0, 0]], ahead]), 0.5, 0.0, 1.0) == pytest.approx(10.0)


def test_boxes_overlap_hand_built_cases():
    ego = np.array([0.0, 0.0, 4.0, 2.0, 0.0])  # x from -2 to 2, y from -1 to 1
    others = np.array(
        [
            [3.9, 0.0, 4.0, 2.0, 0.0],  # overlaps by 0.1 m
            [4.1, 0.0, 4.0, 2.0, 0.0],  # 0.1 m gap
            [0.0, 2.3, 4.0, 2.0, math.pi / 2],  # rotated: reaches down to y = 0.3
            [2.9, 1.9, 2.0, 0.2, math.pi / 4],  # diagonal, corners clear of the ego's corner
            [0.0, 0.0, 0.5, 0.5, 0.3],  # inside
        ]
    )
    assert boxes_overlap(ego, others).tolist() == [True, False, True, False, True]


def test_route_command_announces_the_next_manoeuvre_within_the_lookahead():
    turns = [(50.0, 60.0, "left"), (160.0, 168.0, "straight"), (250.0, 262.0, "right")]
    assert route_command(turns, 30.0, lookahead=10.0) == STRAIGHT
    assert route_command(turns, 41.0, lookahead=10.0) == LEFT
    assert route_command(turns, 59.0, lookahead=10.0) == LEFT  # until the connector ends
    assert route_command(turns, 60.5, lookahead=10.0) == STRAIGHT
    assert route_command(turns, 155.0, lookahead=10.0) == STRAIGHT  # a straight junction
    assert route_command(turns, 245.0, lookahead=10.0) == RIGHT
    assert route_command(turns, 300.0, lookahead=10.0) == STRAIGHT


@pytest.mark.slow
def test_data_stats_command_grid_is_the_sweep_of_the_default_command():
    """`data_stats.py --command-grid` (the sweep docs/closed_loop.md quotes): its d = 10 m, e = 0 cell
    and per-command row are the split table's route-command row, and it has the speed-proportional rows."""
    result = run_script(["scripts/data_stats.py", "--split", "val", "--scenes", "1", "--command-grid"], REPO)
    assert result.returncode == 0, result.stderr[-3000:]
    out = result.stdout
    agree, per = re.search(r"\| route command = UniAD command \| ([\d.]+) % \((.*)\) \|", out).groups()
    grid_row = re.search(r"^\| 10 m \| (.*) \|$", out, re.M).group(1).split(" | ")
    assert len(grid_row) == 6 and grid_row[0] == f"{agree} %"
    detail = re.search(r"^\| 10 m \| 0 m \| (.*) \|$", out, re.M).group(1).split(" | ")
    assert detail[0] == f"{agree} %" and per == ", ".join(
        f"{name} {cell}" for name, cell in zip(("right", "left", "straight"), detail[1:4])
    )
    assert "| 1.5 s x speed | 0 m |" in out


def test_departure_from_ego_state_extrapolation():
    straight = extrapolate(10.0, 0.0, 0.0)
    assert straight[:, 1] == pytest.approx(5.0 * np.arange(1, 7)) and np.abs(straight[:, 0]).max() < 1e-12
    status = np.array([[0.0, 10.0, 0.0, 0.0, 0.0, 10.0]] * 2)
    braking = straight.copy()
    braking[3:, 1] = braking[2, 1]  # the expert stops after 1.5 s
    assert departs(status, np.stack([straight, braking])).tolist() == [False, True]
    left = extrapolate(5.0, 0.0, 0.3)
    assert (left[:, 0] < 0).all()  # counter-clockwise turn goes to -x (left)


def test_config_file_matches_the_code_defaults_and_refuses_data_seeds():
    cfg = OmegaConf.load(f"{CONFIG_DIR}/closed_loop.yaml")
    assert ClosedLoopConfig.from_dict(OmegaConf.to_container(cfg.sim)) == ClosedLoopConfig()
    with pytest.raises(ValueError, match="unknown key"):
        ClosedLoopConfig.from_dict({"controller": {"kp_typo": 1.0}})
    with pytest.raises(ValueError, match="town_seed 2002"):
        RouteSetConfig(town_seed=2002)
    with pytest.raises(
        ValueError, match=r"agent_status='smooth' is not one of \['step', 'interval', 'no_accel'\]"
    ):
        ClosedLoopConfig.from_dict({"agent_status": "smooth"})


def test_junction_passages_are_scored_one_by_one():
    """Four connectors, each meeting another outcome; a fifth the route never reaches."""
    from uad.closed_loop.junctions import APPROACH, EXIT, JunctionMonitor, turn_counts

    turns = [(20.0, 30.0, "left"), (60.0, 70.0, "right"), (100.0, 110.0, "straight"), (140.0, 150.0, "left")]
    turns += [(300.0, 310.0, "right"), (5.0, 15.0, "right")]  # past the route's length; before take-over
    monitor = JunctionMonitor(turns, start=10.0, length=200.0)
    spans = [(p.start, p.end) for p in monitor.passages]
    assert spans == [
        (10.0 - APPROACH, 20.0 + EXIT),
        (50.0 - APPROACH, 60.0 + EXIT),
        (90.0 - APPROACH, 100.0 + EXIT),
        (130.0 - APPROACH, 140.0 + EXIT),
    ]
    for progress in np.arange(0.0, 135.0, 0.5):
        outside = 52.0 <= progress <= 53.0  # in the right turn
        collision = progress == 95.0  # in the straight crossing
        monitor.update(progress, outside, collision)
    junctions = monitor.finish(completed=False)  # blocked at 134.5 m: in the last left turn
    assert [j["outcome"] for j in junctions] == ["in_lane", "left_lane", "collided", "blocked"]
    counts = turn_counts([junctions, [{"command": "left", "outcome": "not_reached"}]])
    assert counts["left"] == {
        "in_lane": 1,
        "left_lane": 0,
        "collided": 0,
        "blocked": 1,
        "not_reached": 1,
        "passages": 2,
        "success": 0.5,
    }
    assert counts["right"]["left_lane"] == 1 and counts["straight"]["collided"] == 1
    assert counts["right"]["success"] == 0.0
    empty = turn_counts([])
    assert empty["left"]["passages"] == 0 and math.isnan(empty["left"]["success"])
    # a route that reaches its end comes out of a passage cut short by it
    short = JunctionMonitor([(20.0, 30.0, "left")], start=0.0, length=35.0)
    short.update(34.9, False, False)
    assert short.finish(completed=True)[0]["outcome"] == "in_lane"


@pytest.mark.slow
def test_data_stats_object_pixels_scale_with_image_size_and_shrink_with_distance():
    """`data_stats.py --object-pixels` (the pedestrian sizes docs/closed_loop.md quotes): a box's image
    rectangle is the pinhole's, so doubling the image doubles every median, and farther is smaller."""

    def medians(h, w):
        command = ["scripts/data_stats.py", "--split", "val", "--scenes", "1", "--rig", "stp3"]
        result = run_script([*command, "--image-size", str(h), str(w), "--object-pixels"], REPO)
        assert result.returncode == 0, result.stderr[-3000:]
        assert f"## objects in CAM_FRONT at {h} x {w} px" in result.stdout
        rows = re.findall(
            r"^\| (pedestrian|vehicle) \| ([\d-]+) m \| (\d+) \| ([\d.]+) \[", result.stdout, re.M
        )
        return {(group, band): float(height) for group, band, count, height in rows if int(count) >= 5}

    small, large = medians(64, 112), medians(128, 224)
    assert set(small) == set(large) and len(small) >= 3
    for key in small:
        assert large[key] == pytest.approx(2 * small[key], rel=0.1), key
    for group in {g for g, _ in small}:
        heights = [small[k] for k in sorted(small, key=lambda k: float(k[1].split("-")[0])) if k[0] == group]
        assert heights == sorted(heights, reverse=True), (group, heights)
