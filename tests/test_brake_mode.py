"""`model.planner.brake_mode`: a braking plan mode picked by a classifier. The label comes from the
expert's future against the prior's plan, each mode imitates only its own samples, and evaluation
takes the mode the classifier picks."""

from __future__ import annotations

import copy
import math

import pytest
import torch

from test_plan_prior import planning_inputs
from uad.geometry import rotate_points
from uad.model import UAD
from uad.model.brake_mode import brake_labels
from uad.model.example_batch import example_batch, toy_config
from uad.model.head_activity import head_activity


def straight(reach: float, steps: int = 6) -> torch.Tensor:
    """[T, 2] waypoints along +y, evenly spaced up to `reach` metres."""
    y = torch.linspace(reach / steps, reach, steps)
    return torch.stack([torch.zeros(steps), y], -1)


def test_labels_mark_an_expert_that_ends_short_of_the_prior_and_nothing_else():
    prior = torch.stack([straight(10.0)] * 5)  # (5, T, 2)
    gt = torch.stack([straight(3.0), straight(9.0), straight(3.0), straight(3.0), straight(3.0)])
    mask = torch.ones(5, 6)
    prior[2] = straight(0.5)  # a prior plan at a stand: never braking
    mask[3, 3:] = 0  # reach compared at the last valid step: 1.5 m against the prior's 5 m
    gt[3, 3:] = 100.0  # (what lies past it is not read)
    mask[4] = 0  # no valid step at all
    labels = brake_labels(prior, gt, mask, ratio=0.7)
    assert labels.tolist() == [True, False, False, True, False]


def test_labels_are_the_same_in_a_rotated_view():
    torch.manual_seed(0)
    prior, gt = torch.randn(8, 6, 2) * 5, torch.randn(8, 6, 2) * 5
    mask = torch.ones(8, 6)
    labels = brake_labels(prior, gt, mask, ratio=0.7)
    r = math.radians(90)
    assert labels.any() and not labels.all()
    assert torch.equal(brake_labels(rotate_points(prior, r), rotate_points(gt, r), mask, 0.7), labels)


def brake_config(**planner) -> dict:
    return toy_config(
        use_ego_status=True,
        planner={"heads": 2, "prior": "ego_state_mlp", "brake_mode": True, **planner},
    )


@pytest.mark.parametrize(
    ("planner", "message"),
    [
        ({"brake_mode": True}, "brake_mode=true labels braking against the plan prior's reach: it needs"),
        ({"prior": "ego_state_mlp", "brake_ratio": 1.5}, "brake_ratio=1.5 must be in"),
        ({"prior": "ego_state_mlp", "brake_pos_weight": 0.0}, "brake_pos_weight=0.0 must be > 0"),
    ],
)
def test_bad_brake_settings_are_named(planner, message):
    with pytest.raises(ValueError, match=message):
        UAD(toy_config(use_ego_status=True, planner={"heads": 2, **planner}))


@pytest.fixture(scope="module")
def fitted():
    torch.manual_seed(0)
    model = UAD(brake_config())
    model.fit_plan_prior(planning_inputs(), seed=5)
    return model


@pytest.fixture
def model_and_batch(fitted):
    """A fresh copy of the fitted model (tests change its weights) and a batch."""
    return copy.deepcopy(fitted), example_batch(batch_size=2, image_hw=(64, 112), bev_size=20, seed=1)


def test_evaluation_takes_the_mode_the_classifier_picks(model_and_batch):
    model, batch = model_and_batch
    model.eval()
    with torch.no_grad():
        prior = model.plan_prior(batch)
        out = model(batch)
        torch.testing.assert_close(out["traj"], prior, rtol=0, atol=1e-5)  # both modes start at the prior
        model.planner.brake.regression[-1].bias.fill_(-0.3)  # the braking mode: 0.3 m/step shorter in y
        classifier = model.planner.brake.classifier[-1]
        classifier.weight.zero_()
        classifier.bias.fill_(5.0)  # p(brake) ~ 1
        braking = model(batch)
        classifier.bias.fill_(-5.0)
        going = model(batch)
    torch.testing.assert_close(braking["traj"], braking["brake_traj"])
    assert not torch.allclose(braking["traj"], prior, atol=1e-2)
    torch.testing.assert_close(going["traj"], prior, rtol=0, atol=1e-5)


def test_head_activity_counts_the_braking_mode(model_and_batch):
    model, batch = model_and_batch
    model.eval()
    stopping = {**batch, "gt_traj": batch["gt_traj"] * 0.1}  # the expert brakes on both samples
    with torch.no_grad():
        classifier = model.planner.brake.classifier[-1]
        classifier.weight.zero_()
        classifier.bias.fill_(-5.0)
        never = head_activity(model, [stopping])
        classifier.bias.fill_(5.0)
        always = head_activity(model, [stopping])
    assert never["brake_taken"] == 0.0 and never["brake_recall"] == 0.0
    assert always["brake_taken"] == 1.0 and always["brake_recall"] == 1.0


def test_each_mode_imitates_only_its_own_samples(model_and_batch):
    model, batch = model_and_batch
    model.train()
    with torch.no_grad():
        prior = model.plan_prior(batch)
    assert (prior[:, -1].norm(dim=-1) >= 1.0).all()  # (the batch moves: both samples can be braking)

    def gradients(gt):
        model.zero_grad()
        labelled = {**batch, "gt_traj": gt, "gt_traj_mask": torch.ones_like(gt[..., 0])}
        total, terms = model.loss(labelled, model(labelled))
        total.backward()
        go = model.planner.regression[-1].weight.grad.abs().sum()
        brake = model.planner.brake.regression[-1].weight.grad.abs().sum()
        classifier = model.planner.brake.classifier[-1].weight.grad.abs().sum()
        return float(go), float(brake), float(classifier), terms

    go, brake, classifier, terms = gradients(prior * 1.2)  # the expert goes on: no braking sample
    assert go > 0 and brake == 0 and classifier > 0
    assert float(terms["brake_rate"]) == 0.0 and float(terms["brake"]) > 0
    go, brake, classifier, terms = gradients(prior * 0.2)  # the expert brakes on both
    assert brake > 0 and classifier > 0
    assert float(terms["brake_rate"]) == 1.0
