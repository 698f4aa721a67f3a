"""The plan priors (`model.planner.prior=ego_state_mlp | target_point_mlp`): each is its baseline,
the model starts from it, rotated views rotate it, it is frozen, and a checkpoint carries it."""

from __future__ import annotations

import math

import pytest
import torch

from uad.baselines.ego_state_mlp import EgoStateMLPBaseline
from uad.geometry import rotate_points
from uad.model import UAD
from uad.model.example_batch import example_batch, toy_config


def planning_inputs(samples: int = 16) -> dict:
    """Whole-split planning inputs (no pixels) from the example batch generator."""
    b = example_batch(batch_size=samples, image_hw=(8, 8), bev_size=20, seed=3)
    return {k: b[k] for k in ("ego_motion", "ego_status", "command", "gt_traj", "gt_traj_mask")}


def prior_config(**overrides) -> dict:
    return toy_config(use_ego_status=True, planner={"heads": 2, "prior": "ego_state_mlp"}, **overrides)


@pytest.fixture(scope="module")
def fitted():
    torch.manual_seed(0)
    model = UAD(prior_config())
    inputs = planning_inputs()
    model.fit_plan_prior(inputs, seed=5)
    return model, inputs


def test_prior_is_the_ego_state_mlp_baseline_and_the_model_starts_from_it(fitted):
    model, inputs = fitted
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=1)
    baseline = EgoStateMLPBaseline(6).fit(inputs, seed=5).predict(batch)
    model.eval()
    with torch.no_grad():
        traj = model(batch)["traj"]
    # the head's last layer starts at zero, so the untrained model's plan is the baseline's plan
    torch.testing.assert_close(traj, baseline, rtol=0, atol=1e-5)


def test_target_point_prior_is_the_target_point_mlp_and_the_model_starts_from_it():
    from uad.baselines.target_point_mlp import TargetPointMLPBaseline

    inputs = planning_inputs()
    inputs["target_point"] = torch.randn(len(inputs["command"]), 2) * 5 + torch.tensor([0.0, 20.0])
    torch.manual_seed(0)
    cfg = toy_config(
        use_ego_status=True, use_target_point=True, planner={"heads": 2, "prior": "target_point_mlp"}
    )
    model = UAD(cfg)
    model.fit_plan_prior(inputs, seed=5)
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=1)
    batch["target_point"] = torch.tensor([[3.0, 19.0], [-6.0, 17.0]])
    baseline = TargetPointMLPBaseline(6).fit(inputs, seed=5).predict(batch)
    with torch.no_grad():
        traj = model.eval()(batch)["traj"]
    torch.testing.assert_close(traj, baseline, rtol=0, atol=1e-5)


def test_rotated_views_rotate_the_prior_and_the_prior_never_trains(fitted):
    model, _ = fitted
    model.train()
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=2)
    out = model(batch)
    prior = out["prior_traj"]
    captured = {}
    original_plan = model.plan

    def spy(queries, command, ego_status=None, heading=None, prior=None, target_point=None, bev=None):
        if heading is not None:  # the three rotated views come as one batch, view after view
            n = len(heading) // 3
            for k in range(3):
                captured[round(math.degrees(float(heading[k * n])))] = prior[k * n : (k + 1) * n]
        return original_plan(queries, command, ego_status, heading, prior, target_point, bev)

    model.plan = spy
    try:
        total, _ = model.loss(batch, out)
    finally:
        del model.plan
    assert sorted(captured) == [90, 180, 270]
    for r, p in captured.items():
        torch.testing.assert_close(p, rotate_points(prior, math.radians(r)))
    total.backward()
    assert all(p.grad is None for p in model.plan_prior.parameters())
    assert all(not p.requires_grad for p in model.plan_prior.parameters())
    assert model.plan_prior.training is False


def test_checkpoint_carries_the_fitted_prior(fitted):
    model, _ = fitted
    restored = UAD(prior_config())
    assert not bool(restored.plan_prior.fitted)
    restored.load_state_dict(model.state_dict())
    assert bool(restored.plan_prior.fitted)
    torch.testing.assert_close(restored.plan_prior.mean, model.plan_prior.mean)


def test_unfitted_prior_and_bad_settings_are_errors():
    model = UAD(prior_config())
    batch = example_batch(batch_size=1, image_hw=(64, 112), bev_size=20)
    with pytest.raises(RuntimeError, match="model.planner.prior=ego_state_mlp is not fitted"):
        model.eval()(batch)
    with pytest.raises(ValueError, match="needs model.use_ego_status=true"):
        UAD(toy_config(use_ego_status=False, planner={"heads": 2, "prior": "ego_state_mlp"}))
    with pytest.raises(
        ValueError, match="reads the route's target point: it needs model.use_target_point=true"
    ):
        UAD(toy_config(use_ego_status=True, planner={"heads": 2, "prior": "target_point_mlp"}))
    with pytest.raises(ValueError, match=r"model.planner.prior='kalman' must be null or one of"):
        UAD(toy_config(use_ego_status=True, planner={"heads": 2, "prior": "kalman"}))


def test_prior_does_not_change_the_other_weights_initialisation():
    torch.manual_seed(0)
    plain = UAD(toy_config(use_ego_status=True))
    torch.manual_seed(0)
    with_prior = UAD(prior_config())
    prior_keys = {k for k in with_prior.state_dict() if k.startswith("plan_prior.")}
    for k, v in plain.state_dict().items():
        if not k.startswith("planner.regression.2."):  # zero-initialised with a prior
            torch.testing.assert_close(with_prior.state_dict()[k], v, msg=k)
    assert prior_keys


def test_prior_residual_weight_emphasises_the_samples_the_prior_misses(fitted):
    from uad.model import losses

    model, _ = fitted
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=4)
    model.train()
    out = model(batch)
    targets = {"gt_traj": batch["gt_traj"], "gt_traj_mask": batch["gt_traj_mask"]}
    assert model._prior_residual_weight(out, targets) is None  # off by default: the paper's L_imi
    model.config.planner.prior_residual_weight = 2.0
    try:
        weight = model._prior_residual_weight(out, targets)
    finally:
        model.config.planner.prior_residual_weight = 0.0
    mask = batch["gt_traj_mask"]
    residual = ((out["prior_traj"] - batch["gt_traj"]).norm(dim=-1) * mask).sum(1) / mask.sum(1)
    torch.testing.assert_close(weight, 1 + 2.0 * residual)
    # the weighted L1 is the weighted mean of each sample's own L1: a sample of weight w counts w times
    traj = out["traj"].detach()
    per_sample = [
        losses.imitation_loss(traj[i : i + 1], batch["gt_traj"][i : i + 1], mask[i : i + 1]) for i in (0, 1)
    ]
    steps = mask.sum(1)
    expected = sum(weight[i] * steps[i] * per_sample[i] for i in (0, 1)) / (weight * steps).sum()
    torch.testing.assert_close(losses.imitation_loss(traj, batch["gt_traj"], mask, weight), expected)


def test_prior_residual_weight_needs_a_prior_and_a_sign():
    with pytest.raises(
        ValueError, match="prior_residual_weight=1.0 weighs samples .* it needs model.planner.prior"
    ):
        UAD(toy_config(use_ego_status=True, planner={"heads": 2, "prior_residual_weight": 1.0}))
    with pytest.raises(ValueError, match=r"model.planner.prior_residual_weight=-1.0 must be >= 0"):
        UAD(
            toy_config(
                use_ego_status=True,
                planner={"heads": 2, "prior": "ego_state_mlp", "prior_residual_weight": -1.0},
            )
        )


def test_planner_activation_is_checked_and_a_leaky_head_cannot_die():
    with pytest.raises(
        ValueError, match=r"model.planner.activation='gelu' must be one of \('relu', 'leaky_relu'\)"
    ):
        UAD(toy_config(planner={"heads": 2, "activation": "gelu"}))
    batch = example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=4)
    grads = {}
    for activation in ("relu", "leaky_relu"):
        torch.manual_seed(0)
        model = UAD(toy_config(use_ego_status=True, planner={"heads": 2, "activation": activation}))
        hidden, last = model.planner.regression[0], model.planner.regression[-1]
        with torch.no_grad():  # every hidden unit below zero on every input: a dead ReLU layer
            hidden.bias.fill_(-1e3)
            last.weight.fill_(0.1)
        model.train()(batch)["traj"].sum().backward()
        grads[activation] = hidden.weight.grad.abs().sum()
    assert grads["relu"] == 0  # a dead ReLU unit gets no gradient, so it never comes back
    assert grads["leaky_relu"] > 0  # a leaky one still does


def test_head_activity_measures_the_correction_and_the_live_units(fitted):
    from uad.model.head_activity import head_activity

    model, _ = fitted
    model.eval()
    batches = [example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=s) for s in (4, 5)]
    start = head_activity(model, batches)  # the last layer starts at zero: the plan is the prior's
    assert start["samples"] == 4 and start["correction_m"] == 0 and start["correction_std_m"] == 0
    assert 0 < start["hidden_live"] <= 1
    assert start["brake_taken"] is None and start["brake_recall"] is None  # no braking mode
    hidden, last = model.planner.regression[0], model.planner.regression[-1]
    saved = {k: v.clone() for k, v in model.planner.regression.state_dict().items()}
    try:
        with torch.no_grad():
            last.bias.fill_(0.5)  # a constant correction: every step moves 0.5 m along x and y
            hidden.bias.fill_(-1e3)  # with no live unit
        dead = head_activity(model, batches)
        steps = torch.arange(1, model.config.num_steps + 1, dtype=torch.float32)
        assert dead["hidden_live"] == 0
        assert dead["correction_m"] == pytest.approx(float((steps * 0.5 * math.sqrt(2)).mean()), rel=1e-5)
        assert dead["correction_std_m"] == pytest.approx(0, abs=1e-5)
    finally:
        model.planner.regression.load_state_dict(saved)
    with pytest.raises(ValueError, match="head_activity: no batches"):
        head_activity(model, [])
