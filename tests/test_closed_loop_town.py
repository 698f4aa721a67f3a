"""Closed loop in the synthetic town: the world reuses the town faithfully, the agent sees what the
dataset would render, and the criteria fire when and as they should (DESIGN.md §11)."""

import math

import numpy as np
import pytest
import torch

from train_helpers import tiny_checkpoint
from uad.closed_loop import ClosedLoopConfig, run_route
from uad.closed_loop.agents import Agent, ExpertAgent, UADAgent
from uad.closed_loop.collision import contacts
from uad.closed_loop.monitor import RouteMonitor, ScoreConfig
from uad.closed_loop.observation import Observer, ego_status
from uad.closed_loop.routes import RouteSpec
from uad.closed_loop.world import TownWorld
from uad.data.batch import MODEL_INPUT_KEYS
from uad.data.synthetic import SyntheticTownDataset
from uad.data.synthetic.simulation import simulate_scene
from uad.data.synthetic.target_point import route_target
from uad.data.synthetic.targets import to_frame


class RouteFollower(Agent):
    """Privileged test agent: drives along the route at a fixed speed, blind to everything else,
    optionally shifted `offset` metres to the right between route arc lengths `shift`."""

    name, title, reads, privileged = "follower", "Route follower", (), True

    def __init__(self, speed: float, offset: float = 0.0, shift=(0.0, 0.0)):
        self.speed, self.offset, self.shift = speed, offset, shift

    def reset(self, world=None):
        self.world = world

    def plan(self, batch):
        w = self.world
        s = w.tracker.s + self.speed * 0.5 * np.arange(1, 7)
        xy, heading = w.route.path.at(s)
        on = (s > self.shift[0]) & (s < self.shift[1])
        right = np.stack([np.sin(heading), -np.cos(heading)], 1)
        return to_frame(xy + (self.offset * on)[:, None] * right, w.ego_pose)


class Standing(Agent):
    name, reads = "standing", ()

    def plan(self, batch):
        return np.zeros((6, 2))


def test_world_replays_the_open_loop_scene_and_senses_what_the_dataset_renders():
    """With the ego left to the town's expert and no reactive behaviour, TownWorld is simulate_scene
    step for step; the agent's cameras and ego motion are bit-identical to the dataset's sample."""
    seed, index = 2002, 1
    scene = simulate_scene(seed, index)
    world = TownWorld(seed, index, reactive=False)
    dataset = SyntheticTownDataset("val", image_size=(64, 112), num_scenes={"val": 2}, target_point=20.0)
    observer = Observer((64, 112), queue_length=2)
    for step in range(scene.keyframe_steps[2] + 1):
        if step in scene.keyframe_steps:
            k = int(np.flatnonzero(scene.keyframe_steps == step)[0])
            xy, _, _ = world.actor_state()
            np.testing.assert_allclose(xy, scene.actor_xy[k], atol=1e-9)
            np.testing.assert_allclose(world.ego_pose[:2], scene.ego_xy[step], atol=1e-9)
            observer.record(world)
            target = route_target(world.route, world.tracker.s, world.ego_pose, 20.0)
            batch = observer.batch(
                ego_status(world.ego_speed, world.ego_accel, world.ego_yaw_rate), 2, target
            )
        world.step_as_expert()
    sample = dataset[index * 40 + 2]
    assert set(batch) == set(MODEL_INPUT_KEYS)
    # the route's target point: the closed loop's tracker and the dataset's search find the same
    # arc length (both 0.5 m path points); on the route, the point lies 20 m of arc ahead
    torch.testing.assert_close(batch["target_point"][0], sample["target_point"], atol=1e-4, rtol=0)
    assert 19.0 < float(sample["target_point"].norm()) <= 20.5
    assert torch.equal(batch["images"][0], sample["images"])
    assert torch.equal(batch["lidar2img"][0], sample["lidar2img"])
    torch.testing.assert_close(batch["ego_motion"][0], sample["ego_motion"], atol=1e-5, rtol=0)
    # the CAN bus of closed loop uses backward differences (no future): speed equal, the rest close
    assert batch["ego_status"][0, 5] == pytest.approx(float(sample["ego_status"][5]), abs=1e-4)


@pytest.mark.slow
def test_standing_agent_is_stopped_as_blocked():
    cfg = ClosedLoopConfig(score=ScoreConfig(blocked_time=5.0))
    result = run_route(Standing(), RouteSpec("r", 4004, 1, 120.0), cfg)
    assert result.end == "blocked"
    # full brake from the warm-up speed stops it within about 1.5 s; 5 s without progress later it ends
    assert 5.0 < result.duration <= 7.0
    assert result.score["rc"] < 10.0
    assert [i.kind for i in result.infractions][-1] == "blocked"


class StatusRecorder(Standing):
    """Stands still and keeps the ego status of every batch it is handed."""

    name, reads = "recorder", ("ego_status", "command")

    def __init__(self):
        self.seen = []

    def plan(self, batch):
        self.seen.append(batch["ego_status"][0].numpy().copy())
        return super().plan(batch)


@pytest.mark.slow
@pytest.mark.parametrize("kind", ["step", "interval", "no_accel"])
def test_route_json_ticks_hold_what_the_agent_saw_and_planned(kind):
    agent = StatusRecorder()
    cfg = ClosedLoopConfig(agent_status=kind, score=ScoreConfig(blocked_time=3.0))
    result = run_route(agent, RouteSpec("r", 4004, 1, 120.0), cfg)
    ticks = result.to_dict()["ticks"]
    seen = np.stack(agent.seen)  # (ticks, 6)
    assert len(ticks) == len(seen) == result.timing["ticks"] > 3
    assert [t["t"] for t in ticks] == pytest.approx(0.5 * np.arange(len(ticks)))
    np.testing.assert_allclose([t["speed"] for t in ticks], seen[:, 5], atol=1e-3)
    np.testing.assert_allclose([t["accel"] for t in ticks], seen[:, 3], atol=1e-3)
    assert all(t["plan"] == [[0.0, 0.0]] * 6 and t["plan_speed"] == [0.0] * 6 for t in ticks)
    # the standing plan brakes fully from the hand-over speed: the one-step and interval readings differ
    braking = seen[1:3, 3]
    if kind == "no_accel":
        assert (seen[:, 2:4] == 0).all()
    elif kind == "interval":
        # 0.5 s of full braking from speed v: (v_now - v_before) / 0.5 s
        assert braking == pytest.approx((seen[1:3, 5] - seen[0:2, 5]) / 0.5, abs=1e-3)
    else:
        assert (braking < -1.0).all()


@pytest.mark.slow
def test_collision_is_recorded_at_the_step_it_happens():
    """A blind agent runs into the slower car ahead on route 4004-003; the infraction carries the
    time of the first step at which the two footprints overlap, and that car's id and class."""
    steps = []
    update = RouteMonitor.update

    def spy(self, world, time):
        steps.append((time, {c[1] for c in contacts(world)}))
        return update(self, world, time)

    RouteMonitor.update = spy
    try:
        result = run_route(RouteFollower(11.0), RouteSpec("r", 4004, 3, 60.0))
    finally:
        RouteMonitor.update = update
    hits = [i for i in result.infractions if i.kind == "collision_vehicle"]
    assert hits, result.infractions
    first = hits[0]
    touching = [t for t, ids in steps if first.actor in ids]
    assert first.time == pytest.approx(touching[0])
    assert all(first.actor not in ids for t, ids in steps if t < first.time)
    assert first.actor_class == "car" and result.score["penalty"] <= 0.6


@pytest.mark.slow
def test_driving_off_the_road_reduces_route_completion():
    """20 m of route driven 5 m right of the lane (on the kerb and sidewalk) are taken off RC."""
    spec = RouteSpec("r", 4004, 1, 80.0)
    clean = run_route(RouteFollower(6.0), spec)
    world = TownWorld(4004, 1)
    for _ in range(30):  # the warm-up: where the agent takes over
        world.step_as_expert()
    start = world.tracker.s
    off = run_route(RouteFollower(6.0, offset=5.0, shift=(start + 30.0, start + 50.0)), spec)
    assert clean.end == off.end == "completed"
    assert clean.score["ds"] == 100.0 and clean.outside == 0.0
    assert 15.0 < off.outside < 30.0
    assert off.score["rc"] == 100.0 and off.score["rc_in_lanes"] == pytest.approx(
        100 * (1 - off.outside / off.progress)
    )
    assert off.score["ds"] < 80.0
    assert any(i.kind == "outside_route_lanes" and i.detail == "off road" for i in off.infractions)
    # the shift ends inside the approach of the route's left turn: that passage left the lane
    assert [(j["command"], j["outcome"]) for j in clean.junctions] == [("left", "in_lane")]
    assert [(j["command"], j["outcome"]) for j in off.junctions] == [("left", "left_lane")]


@pytest.mark.slow
def test_same_checkpoint_and_routes_give_the_same_score(tmp_path):
    """A closed-loop run is a pure function of (checkpoint, route set, seed)."""
    ckpt = tiny_checkpoint(tmp_path / "tiny.ckpt")
    spec = RouteSpec("r", 4004, 1, 60.0)
    cfg = ClosedLoopConfig(score=ScoreConfig(timeout_per_metre=0.1, timeout_base=4.0))
    runs = [run_route(UADAgent(ckpt), spec, cfg).to_dict() for _ in range(2)]
    for run in runs:
        run.pop("timing_s")
    assert runs[0] == runs[1]
    assert runs[0]["duration_s"] > 0 and math.isfinite(runs[0]["ds"])


@pytest.mark.slow
def test_expert_completes_a_route_with_a_turn():
    result = run_route(ExpertAgent(), RouteSpec("r", 4004, 1, 90.0))
    assert result.end == "completed" and result.score["ds"] == 100.0
    # its one junction passage (the connector it takes over on is not one) is a left turn, in lane
    assert [(j["command"], j["outcome"]) for j in result.junctions] == [("left", "in_lane")]
