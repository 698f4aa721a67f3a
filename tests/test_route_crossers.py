"""Extra pedestrians crossing the ego's route (`data.dataset.crossers`, `recovery.crossers`): more of the
situations only the cameras resolve in the train split, the rest of every scene as without them, and
the val/test scenes and earlier round files untouched."""

from __future__ import annotations

import json
from dataclasses import replace

import numpy as np
import pytest
import torch

from uad.classes import CLASSES
from uad.closed_loop import ClosedLoopConfig, run_route
from uad.closed_loop.agents import ExpertAgent
from uad.closed_loop.recording import DriveRecording
from uad.closed_loop.recovery import RecoveryConfig, recovery_routes
from uad.closed_loop.world import TownWorld
from uad.data.synthetic import SyntheticTownDataset
from uad.data.synthetic.driven import episode_key, replay
from uad.data.synthetic.roads import generate_network
from uad.data.synthetic.simulation import simulate_scene
from uad.data.synthetic.spawn import spawn

PEDESTRIAN = CLASSES.index("pedestrian")
SMALL = dict(image_size=(40, 72), num_scenes={"train": 1, "val": 1, "test": 1})


def test_crossers_add_pedestrians_and_draw_the_rest_of_the_scene_as_without():
    plain, more = simulate_scene(1001, 3), simulate_scene(1001, 3, crossers=3)
    n = len(plain.labels)
    # the same town, route, buildings and actors, then up to three pedestrians more
    np.testing.assert_array_equal(plain.route.path.points, more.route.path.points)
    np.testing.assert_array_equal(plain.labels, more.labels[:n])
    np.testing.assert_array_equal(plain.sizes, more.sizes[:n])
    assert all(np.array_equal(a, b) for a, b in zip(plain.buildings, more.buildings))
    assert 1 <= len(more.labels) - n <= 3 and (more.labels[n:] == PEDESTRIAN).all()
    # they cross the route while the ego drives it: some keyframe finds one within 3 m of the route
    path = more.route.path.points
    near = [
        np.min(np.linalg.norm(path[:, None] - more.actor_xy[:, a][None], axis=-1))
        for a in range(n, len(more.labels))
    ]
    assert min(near) < 3.0


def test_the_world_with_crossers_replays_the_scene_with_crossers():
    """TownWorld(crossers=k) without reactive behaviour is simulate_scene(crossers=k) step for step."""
    scene = simulate_scene(1001, 4, crossers=2)
    world = TownWorld(1001, 4, reactive=False, crossers=2)
    assert len(world.labels) == len(scene.labels) > len(TownWorld(1001, 4, reactive=False).labels)
    for step in range(scene.keyframe_steps[3] + 1):
        if step in scene.keyframe_steps:
            k = int(np.flatnonzero(scene.keyframe_steps == step)[0])
            np.testing.assert_allclose(world.actor_state()[0], scene.actor_xy[k], atol=1e-9)
        world.step_as_expert()


def test_crossers_reach_the_train_split_only_and_get_their_own_cache_names(tmp_path):
    train = SyntheticTownDataset("train", crossers=2, cache_dir=str(tmp_path), **SMALL)
    plain = SyntheticTownDataset("train", cache_dir=str(tmp_path), **SMALL)
    assert train.sample_token(5) == "town-train-0000-c2-05" and plain.sample_token(5) == "town-train-0000-05"
    assert train.cache.tag != plain.cache.tag
    assert len(train.scene(0).labels) > len(plain.scene(0).labels)
    val, val_plain = SyntheticTownDataset("val", crossers=2, **SMALL), SyntheticTownDataset("val", **SMALL)
    assert val.crossers == 0 and val.sample_token(5) == val_plain.sample_token(5)
    assert torch.equal(val[5]["images"], val_plain[5]["images"])


def test_bad_crossers_name_the_value():
    with pytest.raises(ValueError, match="crossers must be >= 0, got -1"):
        SyntheticTownDataset("train", crossers=-1, **SMALL)
    with pytest.raises(ValueError, match="recovery: crossers must be >= 0, got -2"):
        RecoveryConfig(episodes=1, crossers=-2)
    rng = np.random.default_rng(0)
    net = generate_network(rng)
    scene = simulate_scene(1001, 0)
    with pytest.raises(ValueError, match="crossers_rng"):
        spawn(net, rng, scene.route, 5.0, 8.0, crossers=1)


def test_recovery_rounds_recorded_before_the_option_keep_their_names():
    """The driving recipe's round file (`logs/driven/recovery-26e842e866ab.json` for RECORDING_VERSION 1)
    keeps its name: crossers=0 leaves the key as it was; crossers > 0 is another round."""
    recipe = dict(episodes=48, town_seed=1001, first_index=1000, length=150.0, min_turns=1, share=1.0, seed=0)
    assert RecoveryConfig(**recipe).key() == "26e842e866ab"
    assert RecoveryConfig(**recipe, crossers=3).key() != "26e842e866ab"


@pytest.mark.slow
def test_a_recovery_drive_with_crossers_replays_with_them(tmp_path):
    """The recorded episode names its crossers, its content key differs from the drive without them,
    and the replay rebuilds the world with them (every actor where the live drive had it)."""
    config = RecoveryConfig(episodes=1, length=60.0, min_turns=0, workers=1, dir=str(tmp_path), crossers=2)
    (spec,) = recovery_routes(config)
    assert spec.crossers == 2
    episodes = {}
    for k in (0, 2):
        recording = DriveRecording()
        result = run_route(ExpertAgent(), replace(spec, crossers=k), ClosedLoopConfig(), recording=recording)
        episodes[k] = json.loads(json.dumps(recording.episode(result)))
    assert episodes[2]["crossers"] == 2 and "crossers" not in episodes[0]
    assert episode_key(episodes[2]) != episode_key(episodes[0])
    scene, plain = replay(episodes[2]), replay(episodes[0])
    assert len(scene.labels) > len(plain.labels)
    world = TownWorld(spec.seed, spec.index, crossers=2)
    assert len(world.labels) == len(scene.labels)


def test_baselines_fitted_on_a_run_see_its_crossers(tmp_path):
    """`baselines_fit.run=checkpoint` fits the same-input baselines on the run's own train samples, so
    a run trained with crossers gets baselines fitted with them (the prior it is paired with)."""
    from omegaconf import OmegaConf

    from uad.closed_loop.agents import fit_inputs

    data = {"num_scenes": {"train": 1, "val": 1, "test": 1}, "crossers": 2, "driven": []}
    OmegaConf.save({"data": {"dataset": data}}, tmp_path / "config_resolved.yaml")
    same = fit_inputs("train", run_dir=tmp_path)
    want = SyntheticTownDataset(
        "train", num_scenes={"train": 1}, crossers=2, target_point=20.0
    ).planning_inputs()
    plain = fit_inputs("train", 1)
    assert torch.equal(same["gt_traj"], want["gt_traj"]) and not torch.equal(
        same["gt_traj"], plain["gt_traj"]
    )
