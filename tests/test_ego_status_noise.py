"""Training-time noise on the ego status (`model.augment.status_noise_*`): what it perturbs, by how
much, that it is off by default and in evaluation, and its config errors."""

import pytest
import torch

from uad.model import UAD
from uad.model.ego_status_noise import perturb_ego_status
from uad.model.example_batch import example_batch, toy_config

NOISE = {"status_noise_speed": 0.2, "status_noise_accel": 1.0, "status_noise_yaw_rate": 0.05}


def test_velocity_and_speed_scale_together_and_the_rest_gets_additive_noise():
    torch.manual_seed(0)
    n = 20000
    status = torch.tensor([3.0, 4.0, 0.5, -0.5, 0.1, 5.0]).expand(n, 6).clone()
    before = status.clone()
    out = perturb_ego_status(status, speed=0.2, accel=1.0, yaw_rate=0.05)
    assert torch.equal(status, before)  # the input is not modified
    factor = out[:, 5] / 5.0
    # one factor for velocity and speed: the direction of travel and speed = |v| hold exactly
    assert torch.allclose(out[:, 0], 3.0 * factor, atol=1e-5) and torch.allclose(
        out[:, 1], 4.0 * factor, atol=1e-5
    )
    assert torch.allclose(out[:, 5], torch.hypot(out[:, 0], out[:, 1]), atol=1e-5)
    assert abs(float(factor.mean()) - 1.0) < 0.01 and abs(float(factor.std()) - 0.2) < 0.01
    accel = out[:, 2:4] - before[:, 2:4]
    yaw = out[:, 4] - before[:, 4]
    assert abs(float(accel.std()) - 1.0) < 0.02 and abs(float(accel.mean())) < 0.02
    assert abs(float(yaw.std()) - 0.05) < 0.002
    assert float(factor.min()) >= 0.0
    assert torch.equal(perturb_ego_status(status, 0.0, 0.0, 0.0), status)


def test_only_ego_status_is_perturbed_and_only_when_the_option_is_on():
    b = example_batch(batch_size=2, queue=1, image_hw=(64, 112), bev_size=20, seed=0)
    off = UAD(toy_config(use_ego_status=True))
    assert off.perturb_inputs(b) is b  # the default: the batch as it is
    torch.manual_seed(0)
    model = UAD(toy_config(use_ego_status=True, augment=NOISE)).train()
    noisy = model.perturb_inputs(b)
    assert set(noisy) == set(b) and all(noisy[k] is b[k] for k in b if k != "ego_status")
    assert not torch.equal(noisy["ego_status"], b["ego_status"])
    total, _ = model.loss(noisy, model(noisy))  # the rotated views read the perturbed status too
    assert torch.isfinite(total)


def test_status_noise_errors_name_the_key():
    with pytest.raises(ValueError, match=r"model.augment.status_noise_accel=-1.0 must be >= 0"):
        UAD(toy_config(use_ego_status=True, augment={"status_noise_accel": -1.0}))
    strict = {"use_ego_status": False, "encoder": {"can_bus": False}}
    with pytest.raises(
        ValueError, match="status_noise_speed perturbs ego_status, which this model does not read"
    ):
        UAD(toy_config(**strict, augment={"status_noise_speed": 0.2}))
