"""The direction-aware views' options: the rotated view's command, the heading token, the warm-up."""

import math

import pytest
import torch

from uad.geometry import rotate_points
from uad.model import UAD
from uad.model.direction_aware import rotate_ego_status, rotate_features, view_targets
from uad.model.example_batch import example_batch, toy_config


def make(**augment):
    torch.manual_seed(0)
    return UAD(toy_config(augment={"rotations": [90, 180, 270], **augment}))


def batch():
    return example_batch(batch_size=2, queue=1, image_hw=(64, 112), bev_size=20, seed=0)


def test_rotated_view_command_is_rederived_or_kept():
    b = batch()
    model = make()
    b["gt_traj"] = torch.tensor([[0.0, 2.0 * (t + 1)] for t in range(6)]).expand(2, 6, 2).clone()
    b["command"] = torch.tensor([2, 2])  # STRAIGHT
    rederived = view_targets(b, model.sectors, 1.2, 90.0, "rederive")
    kept = view_targets(b, model.sectors, 1.2, 90.0, "keep")
    # rotated by 90 degrees the straight drive goes to -x: the UniAD rule calls it LEFT
    assert rederived["command"].tolist() == [1, 1] and kept["command"].tolist() == [2, 2]
    expected = rotate_points(b["gt_traj"], math.radians(90.0))
    assert torch.allclose(kept["gt_traj"], expected) and torch.equal(
        kept["direction"], rederived["direction"]
    )
    with pytest.raises(ValueError, match="model.augment.command='turn'"):
        make(command="turn")


def test_heading_token_changes_only_the_rotated_views():
    b = batch()
    model = make(heading_token=True).eval()
    with torch.no_grad():
        out = model(b)
        bev = model.encode_bev(model.encode_images(b["images"]), b["lidar2img"], b["ego_motion"], (64, 112))
        zero = model.head(bev, b["command"], heading=torch.zeros(2))
        quarter = model.head(bev, b["command"], heading=torch.full((2,), math.pi / 2))
    assert torch.allclose(out["traj"], zero["traj"], atol=1e-6)  # inference is the heading-0 view
    assert not torch.allclose(zero["traj"], quarter["traj"])
    assert "heading_embed.weight" not in dict(make().planner.named_parameters())


def test_views_start_after_the_warm_up_step():
    b = batch()
    model = make(start_step=5).train()
    calls = []
    original = model.head
    model.head = lambda *a, **k: calls.append(a[0].shape[0]) or original(*a, **k)
    out = model(b)
    calls.clear()
    _, terms = model.loss(b, out, step=4)
    assert calls == [] and float(terms["cons"]) == 0.0
    _, terms = model.loss(b, out, step=5)
    assert calls == [3 * b["command"].shape[0]] and float(terms["cons"]) > 0.0  # the 3 views in one batch


def test_original_weight_sets_the_share_of_view_zero():
    b = batch()
    plain, weighted, only = make(), make(original_weight=0.5), make(original_weight=1.0)
    for model in (plain, weighted, only):
        model.train()
    torch.manual_seed(1)
    out = plain(b)
    per_view = [float(terms["imi"]) for terms in _view_terms(plain, b, out)]
    _, mean_terms = plain.loss(b, out)
    _, half_terms = weighted.loss(b, out)
    _, only_terms = only.loss(b, out)
    assert float(mean_terms["imi"]) == pytest.approx(sum(per_view) / 4, rel=1e-5)
    assert float(half_terms["imi"]) == pytest.approx(0.5 * per_view[0] + sum(per_view[1:]) / 6, rel=1e-5)
    assert float(only_terms["imi"]) == pytest.approx(per_view[0], rel=1e-5)
    with pytest.raises(ValueError, match="original_weight=1.5"):
        make(original_weight=1.5)


def _view_terms(model, b, out):
    """The imitation loss of each view alone (original, then 90, 180, 270)."""
    from uad.model import losses
    from uad.model.direction_aware import rotate_features

    yield {"imi": losses.imitation_loss(out["traj"], b["gt_traj"], b["gt_traj_mask"])}
    for r in (90, 180, 270):
        tgt = view_targets(b, model.sectors, 1.2, r)
        heading = torch.full((2,), math.radians(r))
        view = model.head(rotate_features(out["bev"], r), tgt["command"], None, heading)
        yield {"imi": losses.imitation_loss(view["traj"], tgt["gt_traj"], tgt["gt_traj_mask"])}


@pytest.mark.parametrize("grad", ["both", "rotated"])
def test_consistency_grad_decides_whether_the_original_plan_moves(grad):
    """L_cons alone (every other weight 0): with `both` its gradient reaches the original view's plan,
    with `rotated` that plan is a fixed target; the term's value is the same either way."""
    torch.manual_seed(0)
    weights = {"spat": 0.0, "drm": 0.0, "imi": 0.0, "dir": 0.0, "cons": 1.0}
    cfg = toy_config(augment={"rotations": [90, 180, 270], "consistency_grad": grad}, loss=weights)
    model = UAD(cfg).train()
    b = batch()
    out = model(b)
    out["traj"].retain_grad()
    total, terms = model.loss(b, out)
    total.backward()
    assert float(terms["cons"]) > 0
    reached = out["traj"].grad is not None and out["traj"].grad.abs().sum() > 0
    assert reached == (grad == "both")
    assert any(p.grad is not None and p.grad.abs().sum() > 0 for p in model.planner.parameters())
    with pytest.raises(ValueError, match="consistency_grad='original'"):
        make(consistency_grad="original")


def test_batched_views_give_the_terms_of_one_head_call_per_view():
    """The rotated views run through the head as one batch; each view's outputs are those of running
    it alone (so batching is only a speed-up)."""
    b = batch()
    model = make().train()
    torch.manual_seed(0)
    out = model(b)
    views = model._rotated_views(b, out, [90.0, 180.0, 270.0])
    for r, view_out, targets in views:
        ego = rotate_ego_status(b["ego_status"], r)
        heading = out["traj"].new_full((b["command"].shape[0],), math.radians(r))
        alone = model.head(rotate_features(out["bev"], r), targets["command"], ego, heading)
        for key in ("traj", "objectness", "direction"):
            torch.testing.assert_close(view_out[key], alone[key], rtol=1e-4, atol=1e-5)
