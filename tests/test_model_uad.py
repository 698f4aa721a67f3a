"""The assembled model: inference inputs, loss terms and their gradients, switches, checkpoints."""

import io

import pytest
import torch

from uad.data.batch import MODEL_INPUT_KEYS
from uad.model import TERMS, UAD
from uad.model import losses as loss_module
from uad.model.example_batch import example_batch, toy_config


def make(seed=0, **overrides):
    torch.manual_seed(seed)
    return UAD(toy_config(**overrides))


def batch(queue=2, bev=20, seed=0):
    return example_batch(batch_size=2, queue=queue, image_hw=(64, 112), bev_size=bev, seed=seed)


def test_inference_runs_on_model_inputs_only():
    model = make().eval()
    inputs = {k: v for k, v in batch().items() if k in MODEL_INPUT_KEYS}
    with torch.no_grad():
        out = model(inputs)
    assert out["traj"].shape == (2, 6, 2) and out["direction"].shape == (2, 6, 3)
    assert out["objectness"].shape == (2, model.sectors.num_tokens) and "bev" not in out
    assert all(torch.isfinite(v).all() for v in out.values())


def test_every_term_is_finite_and_reaches_its_parameters():
    model = make().train()
    b = batch(queue=1)
    out = model(b)
    _, terms = model.loss(b, out)
    assert set(terms) == set(TERMS) and all(torch.isfinite(v) and v > 0 for v in terms.values())
    reach = {
        "spat": [
            "angular.objectness.weight",
            "angular.queries",
            "bev_encoder.queries",
            "backbone.body.layer4.1.bn2.weight",
        ],
        "drm": [
            "decoder.layers.0.prior.proj.weight",
            "decoder.layers.2.posterior.proj.weight",
            "decoder.layers.1.gru.weight_hh",
        ],
        "imi": [
            "planner.regression.2.weight",
            "planner.ego_queries",
            "decoder.layers.5.gru.weight_ih",
            "bev_encoder.queries",
        ],
        "dir": ["planner.direction.weight", "planner.ego_queries"],
        "cons": ["planner.regression.2.weight", "decoder.layers.0.update.kv.weight"],
    }
    params = dict(model.named_parameters())
    for term, names in reach.items():
        for k in TERMS:  # the heads stay built; only this term's weight is non-zero
            setattr(model.config.loss, k, 1.0 if k == term else 0.0)
        total, _ = model.loss(b, out)
        watched = [*names, "angular.objectness.weight"]
        grads = torch.autograd.grad(total, [params[n] for n in watched], retain_graph=True, allow_unused=True)
        for name, grad in zip(watched[:-1], grads[:-1]):
            assert grad is not None and torch.isfinite(grad).all() and grad.abs().sum() > 0, (term, name)
        if term in ("dir", "imi", "cons"):  # planning terms do not reach the objectness head
            assert grads[-1] is None or not grads[-1].any()


@pytest.mark.parametrize(
    ("term", "absent"),
    [("spat", "angular.objectness"), ("drm", "decoder.layers.0.prior"), ("dir", "planner.direction")],
)
def test_zero_weight_head_is_not_built_or_run(term, absent):
    model = make(loss={term: 0.0}).train()
    assert all(not n.startswith(absent) for n, _ in model.named_parameters())
    b = batch(queue=1)
    out = model(b)
    assert {"spat": "objectness", "drm": "kl", "dir": "direction"}[term] not in out
    total, terms = model.loss(b, out)
    assert terms[term] == 0 and torch.isfinite(total)


def test_augmentation_without_consistency(monkeypatch):
    model = make(loss={"cons": 0.0}).train()
    calls = []
    monkeypatch.setattr(loss_module, "consistency_loss", lambda *a: calls.append(1))
    heads = []
    original = model.head
    monkeypatch.setattr(model, "head", lambda *a, **k: heads.append(a[0].shape[0]) or original(*a, **k))
    b = batch(queue=1)
    out = model(b)
    _, terms = model.loss(b, out)
    n = b["command"].shape[0]
    assert (
        not calls and terms["cons"] == 0 and heads == [n, 3 * n]
    )  # the original view, 3 rotated in one batch
    no_aug = make(augment={"rotations": []}).train()
    out = no_aug(b)
    _, terms = no_aug.loss(b, out)
    assert terms["cons"] == 0 and terms["imi"] > 0


def test_no_angular_ablation_runs_over_cells():
    model = make(angular=False, bev_size=10, image_size=[64, 112]).train()
    b = batch(queue=1, bev=10)
    out = model(b)
    assert out["objectness"].shape == (2, 100)
    total, terms = model.loss(b, out)
    total.backward()
    assert all(torch.isfinite(v) for v in terms.values()) and model.planner.ego_queries.grad is not None


def test_ego_status_is_used_only_when_switched_on():
    model = make(use_ego_status=True).eval()
    b = batch(queue=1)
    with torch.no_grad():
        a = model(b)["traj"]
        b["ego_status"] = b["ego_status"] + 5.0
        assert not torch.allclose(a, model(b)["traj"])
        del b["ego_status"]
        with pytest.raises(KeyError, match="ego_status"):
            model(b)


def test_wrong_image_size_is_named():
    model = make().eval()
    b = example_batch(batch_size=1, queue=1, image_hw=(32, 64), bev_size=20)
    with pytest.raises(ValueError, match=r"\[32, 64\] \(H, W\) but model.image_size=\[64, 112\]"):
        model(b)


def test_save_load_round_trip_is_exact():
    model = make(seed=3).eval()
    buf = io.BytesIO()
    torch.save({"config": model.config_dict(), "state_dict": model.state_dict()}, buf)
    buf.seek(0)
    ckpt = torch.load(buf, weights_only=True)
    torch.manual_seed(99)  # a different init, overwritten by the checkpoint
    loaded = UAD.from_dict(ckpt["config"]).eval()
    loaded.load_state_dict(ckpt["state_dict"])
    b = batch(queue=1)
    with torch.no_grad():
        a, c = model(b), loaded(b)
    assert all(torch.equal(a[k], c[k]) for k in a)
    loaded.check_config(ckpt["config"])
    with pytest.raises(ValueError, match=r"model.theta: 6.0 != 4.0"):
        loaded.check_config({**ckpt["config"], "theta": 6.0})


def test_channels_last_changes_layout_not_results():
    b = batch(queue=1)
    with torch.no_grad():
        a = make().eval()(b)["traj"]
        c = make(channels_last=True).eval()(b)["traj"]
    assert torch.allclose(a, c, atol=1e-4)


def test_objectness_targets_follow_the_partition():
    b = batch(queue=1)
    assert make().objectness_targets(b["bev_mask"]).shape == (2, 90)
    cells = make(angular=False, bev_size=20)
    assert torch.equal(cells.objectness_targets(b["bev_mask"]), b["bev_mask"].flatten(1).float())


def test_can_bus_path_reads_ego_status_only_when_switched_on():
    batch = example_batch(batch_size=2, queue=2, image_hw=(64, 112), bev_size=20)
    shifted = {**batch, "ego_status": batch["ego_status"] + 3.0}
    for can_bus in (False, True):
        torch.manual_seed(0)
        model = UAD(toy_config(encoder={"can_bus": can_bus})).eval()
        with torch.no_grad():
            moved = (model(batch)["traj"] - model(shifted)["traj"]).abs().max()
        assert (moved > 0) == can_bus
        assert ("ego_status" in model.config.non_camera_inputs()) == can_bus
    with pytest.raises(KeyError, match="can_bus"):
        model({k: v for k, v in batch.items() if k != "ego_status"})


def test_target_point_is_read_only_when_switched_on_and_turns_with_the_views():
    b = batch(queue=1)
    b["target_point"] = torch.tensor([[1.5, 20.0], [-3.0, 18.0]])
    off = make().eval()
    with torch.no_grad():
        a = off(b)["traj"]
        assert torch.equal(a, off({**b, "target_point": b["target_point"] + 9.0})["traj"])
    model = make(use_target_point=True, augment={"rotations": [90, 180, 270]})
    assert model.config.non_camera_inputs()[-1] == "target_point"
    assert model.config.input_setting() == "strict+target-point"
    with torch.no_grad():
        a = model.eval()(b)["traj"]
        assert not torch.allclose(a, model({**b, "target_point": b["target_point"] + 9.0})["traj"])
    model.train()
    out = model(b)
    total, _ = model.loss(b, out)
    total.backward()
    assert model.planner.target_embed[0].weight.grad.abs().sum() > 0
    # each rotated view reads the point in its own frame: the original's point rotated with the view
    seen = []
    hook = model.planner.target_embed.register_forward_hook(lambda m, i, o: seen.append(i[0].detach()))
    model(b), model._rotated_views(b, model(b), [90])
    hook.remove()
    from uad.geometry import rotate_points
    from uad.model.planner import TARGET_POINT_SCALE

    rotated = rotate_points(b["target_point"], torch.pi / 2) / TARGET_POINT_SCALE
    torch.testing.assert_close(seen[-1], rotated)
    del b["target_point"]
    with pytest.raises(KeyError, match="target_point"):
        model.eval()(b)


def test_input_settings_name_the_paper_rows():
    assert UAD(toy_config()).config.input_setting() == "strict"
    assert UAD(toy_config(encoder={"can_bus": True})).config.input_setting() == "paper"
    assert UAD(toy_config(encoder={"can_bus": True}, use_ego_status=True)).config.input_setting() == "ego"
