"""Non-visual baselines (`uad.baselines`): hand-made constant-velocity cases, the mean trajectory, the
MLPs on a known linear relation, determinism, the same-input pairing, and the sources' planning inputs."""

from __future__ import annotations

import math

import pytest
import torch

from uad.baselines import (
    BASELINES,
    ConstantVelocityBaseline,
    EgoMotionMLPBaseline,
    MeanTrajectoryBaseline,
    baseline_names,
    fit_baselines,
    same_input_baseline,
)
from uad.baselines.features import last_yaw_change, motion_features
from uad.model.config import UADConfig

KEYS = ("ego_motion", "ego_status", "command", "gt_traj", "gt_traj_mask")


def _motion(prev_xy, prev_yaw: float, queue: int = 2) -> torch.Tensor:
    """ego_motion [1, Q, 4, 4]: the previous frame's origin at prev_xy and its heading prev_yaw (rad),
    both in the current planning frame; the current frame is the identity."""
    m = torch.eye(4).repeat(1, queue, 1, 1)
    c, s = math.cos(prev_yaw), math.sin(prev_yaw)
    m[0, -2, :2, :2] = torch.tensor([[c, -s], [s, c]])
    m[0, -2, :2, 3] = torch.tensor(prev_xy)
    return m


def test_constant_velocity_straight_at_5_m_s_gives_exact_waypoints():
    # 5 m/s forward: 0.5 s ago the ego was 2.5 m behind (y is forward), with the same heading
    pred = ConstantVelocityBaseline().predict({"ego_motion": _motion([0.0, -2.5], 0.0)})
    expected = torch.stack([torch.zeros(6), 2.5 * torch.arange(1, 7.0)], -1)[None]  # (1, 6, 2)
    assert torch.equal(pred, expected)
    # a longer queue reads its last pair; a one-frame queue (no history) stands still
    assert torch.equal(
        ConstantVelocityBaseline().predict({"ego_motion": _motion([0.0, -2.5], 0.0, 3)}), expected
    )
    assert torch.equal(
        ConstantVelocityBaseline().predict({"ego_motion": torch.eye(4)[None, None]}), torch.zeros(1, 6, 2)
    )


def test_constant_velocity_on_a_left_turn_follows_the_last_chord():
    # a left turn of radius 20 m, 0.2 rad per 0.5 s: the centre is at (-20, 0); 0.5 s ago the ego was at
    # angle -0.2 about it, heading 0.2 rad to the right of now
    r, phi = 20.0, 0.2
    prev = [r * math.cos(phi) - r, -r * math.sin(phi)]
    motion = _motion(prev, -phi)
    chord = torch.tensor([r * (1 - math.cos(phi)), r * math.sin(phi)])  # the last displacement, current frame
    pred = ConstantVelocityBaseline().predict({"ego_motion": motion})
    assert torch.allclose(pred[0], torch.arange(1, 7.0)[:, None] * chord, atol=1e-5)
    assert last_yaw_change(motion).item() == pytest.approx(phi)  # counter-clockwise = positive
    # no turn-rate extrapolation: the line leaves the circle to the outside (right) of the true future
    future = torch.tensor([[r * math.cos(phi * t) - r, r * math.sin(phi * t)] for t in range(1, 7)])
    assert (pred[0, 1:, 0] > future[1:, 0]).all()


def test_mean_trajectory_per_command_over_valid_steps():
    gt = torch.zeros(3, 6, 2)
    gt[0] = 1.0
    gt[1] = 3.0
    gt[1, 5] = 100.0  # invalid step, ignored
    gt[2] = -2.0
    mask = torch.ones(3, 6)
    mask[1, 5] = 0
    baseline = MeanTrajectoryBaseline().fit(
        dict(gt_traj=gt, gt_traj_mask=mask, command=torch.tensor([2, 2, 1]))
    )
    mean = baseline.mean
    assert torch.allclose(mean[2, :5], torch.full((5, 2), 2.0)) and torch.allclose(mean[2, 5], torch.ones(2))
    assert torch.allclose(mean[1], torch.full((6, 2), -2.0))
    # RIGHT never seen: falls back to the all-command mean of each step
    assert torch.allclose(mean[0, 0], torch.full((2,), 2.0 / 3))
    pred = baseline.predict({"command": torch.tensor([1, 2])})
    assert pred.shape == (2, 6, 2) and torch.equal(pred[0], mean[1])
    restored = MeanTrajectoryBaseline()
    restored.load_state_dict(baseline.state_dict())
    assert torch.equal(restored.mean, mean)


def _linear_split(n: int, seed: int, accel: bool = True) -> dict:
    """Planning inputs where the future is a known linear function of the features: forward at the
    speed the last displacement shows (plus the accel in ego_status), sideways by a per-command rate."""
    g = torch.Generator().manual_seed(seed)
    speed = 10 * torch.rand(n, generator=g)  # m/s
    accel = (torch.rand(n, generator=g) - 0.5) * accel  # m/s^2
    command = torch.randint(3, (n,), generator=g)
    motion = torch.eye(4).repeat(n, 2, 1, 1)
    motion[:, 0, 1, 3] = -0.5 * speed
    status = torch.zeros(n, 6)
    status[:, 2], status[:, 5] = accel, speed
    t = 0.5 * torch.arange(1, 7.0)  # (T,) seconds
    forward = speed[:, None] * t + 0.5 * accel[:, None] * t**2  # (n, T)
    lateral = torch.tensor([1.0, -1.0, 0.0])[command][:, None] * t  # (n, T): right, left, straight
    mask = torch.ones(n, 6)
    mask[: n // 10, 3:] = 0  # some futures end early
    traj = torch.stack([lateral, forward], -1) * mask[..., None]
    return dict(ego_motion=motion, ego_status=status, command=command, gt_traj=traj, gt_traj_mask=mask)


@pytest.mark.slow
def test_mlps_fit_a_linear_relation_to_within_10_cm():
    """Default recipe (3,000 steps of 256): mean |error| on held-out samples under 0.1 m, where the
    waypoints reach 30 m. The ego-motion MLP gets a future without acceleration (it cannot see one);
    constant velocity cannot do the sideways part."""

    def error(baseline, data):
        pred = baseline.predict({k: data[k] for k in baseline.reads})
        valid = (data["gt_traj_mask"][..., None] > 0).expand_as(pred)
        return (pred - data["gt_traj"]).abs()[valid].mean().item()

    with_accel, without = _linear_split(2000, 0), _linear_split(2000, 0, accel=False)
    state = fit_baselines(with_accel, ["ego_state_mlp", "constant_velocity"], seed=0)
    motion = fit_baselines(without, ["ego_motion_mlp"], seed=0)["ego_motion_mlp"]
    errors = {
        "ego_state_mlp": error(state["ego_state_mlp"], _linear_split(500, 1)),
        "ego_motion_mlp": error(motion, _linear_split(500, 1, accel=False)),
        "constant_velocity": error(state["constant_velocity"], _linear_split(500, 1)),
    }
    assert errors["ego_state_mlp"] < 0.1 and errors["ego_motion_mlp"] < 0.1, errors
    assert errors["constant_velocity"] > 0.5, errors


def test_mlp_fit_is_deterministic_and_leaves_global_state_alone():
    data = _linear_split(300, 0)
    threads = torch.get_num_threads()
    torch.manual_seed(123)
    expected_draw = torch.rand(3)
    torch.manual_seed(123)

    def fit(seed):
        baseline = EgoMotionMLPBaseline()
        baseline.steps = 30  # the recipe's loop, shortened: determinism does not depend on its length
        return baseline.fit(data, seed=seed)

    a, b, c = fit(0), fit(0), fit(1)
    assert torch.equal(torch.rand(3), expected_draw)  # the global RNG did not move
    assert torch.get_num_threads() == threads
    pa, pb, pc = (m.predict(data) for m in (a, b, c))
    assert torch.equal(pa, pb) and not torch.equal(pa, pc)
    restored = EgoMotionMLPBaseline()
    restored.load_state_dict(a.state_dict())
    assert torch.equal(restored.predict(data), pa)


def test_predict_reads_only_its_keys_and_names_a_missing_one():
    data = _linear_split(50, 0)
    baselines = fit_baselines(data, ["mean_trajectory", "constant_velocity"])
    for baseline in baselines.values():
        assert baseline.predict({k: data[k] for k in baseline.reads}).shape == (50, 6, 2)
    with pytest.raises(
        KeyError, match=r"'constant_velocity' reads \['ego_motion'\]; the batch has no \['ego_motion'\]"
    ):
        baselines["constant_velocity"].predict({"command": data["command"]})
    with pytest.raises(RuntimeError, match="'ego_state_mlp' is not fitted"):
        BASELINES["ego_state_mlp"]().predict(data)


def test_motion_features_layout():
    features = motion_features(_motion([0.5, -2.0], -0.1), torch.tensor([1]))
    expected = [-0.5, 2.0, math.sin(0.1), math.cos(0.1) - 1, 0.0, 1.0, 0.0]
    assert torch.allclose(features[0], torch.tensor(expected), atol=1e-6)


def test_same_input_baseline_pairs_every_model_input_setting():
    def config(can_bus: bool, ego_status: bool) -> UADConfig:
        cfg = UADConfig(use_ego_status=ego_status)
        cfg.encoder.can_bus = can_bus
        return cfg

    expected = {"strict": "ego_motion_mlp", "paper": "ego_state_mlp", "ego": "ego_state_mlp"}
    expected["ego-no-can-bus"] = "ego_state_mlp"
    for can_bus in (False, True):
        for ego_status in (False, True):
            cfg = config(can_bus, ego_status)
            name = same_input_baseline(cfg.non_camera_inputs())
            assert name == expected[cfg.input_setting()]
            assert set(BASELINES[name].reads) == set(cfg.non_camera_inputs())
    cfg = UADConfig(use_ego_status=True, use_target_point=True)
    assert same_input_baseline(cfg.non_camera_inputs()) == "target_point_mlp"
    assert same_input_baseline(("command", "ego_motion")) == "ego_motion_mlp"  # order does not matter
    with pytest.raises(ValueError, match=r"no learned baseline reads exactly \['command'\]"):
        same_input_baseline(("command",))


def test_baseline_option_values():
    # `true`: every baseline the source can feed; the target-point MLP only where it has the key
    assert baseline_names(True) == tuple(n for n in BASELINES if n != "target_point_mlp")
    assert baseline_names(True, ("ego_motion", "target_point")) == tuple(BASELINES)
    assert baseline_names(False) == () == baseline_names([])
    assert baseline_names(["ego_state_mlp"]) == ("ego_state_mlp",) == baseline_names("ego_state_mlp")
    with pytest.raises(ValueError, match=r"unknown baseline\(s\) \['ego_mlp'\]"):
        baseline_names(["mean_trajectory", "ego_mlp"])


def test_synthetic_planning_inputs_match_the_samples():
    from uad.data.synthetic import SyntheticTownDataset

    ds = SyntheticTownDataset("val", image_size=(32, 56), num_scenes={"val": 1})
    inputs = ds.planning_inputs()
    assert {k: tuple(v.shape) for k, v in inputs.items()} == {
        "ego_motion": (40, 2, 4, 4),
        "ego_status": (40, 6),
        "command": (40,),
        "gt_traj": (40, 6, 2),
        "gt_traj_mask": (40, 6),
    }
    sample = ds[17]  # rendered: the planning inputs are exactly the batch's values
    for key in KEYS:
        assert torch.equal(inputs[key][17], sample[key]), key


def test_nuscenes_planning_inputs_match_the_samples(nuscenes_root):
    from uad.data.nuscenes import NuScenesDataset

    ds = NuScenesDataset(nuscenes_root, "v1.0-mini", "train", image_size=(45, 80), queue_length=3)
    inputs = ds.planning_inputs()
    assert inputs["ego_motion"].shape == (len(ds), 3, 4, 4)
    for i in range(len(ds)):
        sample = ds[i]
        for key in KEYS:
            assert torch.equal(inputs[key][i], sample[key]), (i, key)


@pytest.mark.slow
def test_town_rows_scores_baselines_without_rendering():
    from uad.baselines.score import town_rows

    names = ["mean_trajectory", "constant_velocity"]
    rows = town_rows(names=names, protocols=("uniad",), num_scenes={"train": 1, "val": 1})
    assert list(rows) == ["Mean trajectory", "Constant velocity"]
    for row in rows.values():
        assert row["noavg/n"] == 40 and row["braking/noavg/n"] + row["not_braking/noavg/n"] == 40
        assert row["noavg/l2_avg"] > 0 and "temavg/l2_avg" not in row


@pytest.mark.slow
def test_budget_rows_fit_each_budget_and_score_it():
    from uad.baselines.score import budget_rows

    scenes = {"train": 1}
    # scored on the split they are fitted on: a bigger budget must fit the one train scene better
    rows = budget_rows([(5, 2), (200, 64)], ["ego_state_mlp"], seed=3, split="train", num_scenes=scenes)
    assert list(rows) == [("ego_state_mlp", 5, 2), ("ego_state_mlp", 200, 64)]
    small, large = rows[("ego_state_mlp", 5, 2)], rows[("ego_state_mlp", 200, 64)]
    assert small["noavg/n"] == large["noavg/n"] == 40
    assert large["noavg/l2_avg"] < 0.5 * small["noavg/l2_avg"], (small["noavg/l2_avg"], large["noavg/l2_avg"])
    same = budget_rows([(5, 2)], ["ego_state_mlp"], seed=3, split="train", num_scenes=scenes)
    assert same[("ego_state_mlp", 5, 2)]["noavg/l2_avg"] == small["noavg/l2_avg"]  # a function of the seed
