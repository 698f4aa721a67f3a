"""The dreaming loss's KL options: the plain KL stays the default; KL balancing and free nats send the
gradient where DreamerV2 / V3 send it."""

import pytest
import torch

from uad.model import UAD, UADConfig
from uad.model.config import DecoderConfig
from uad.model.dreaming_decoder import DreamingDecoder
from uad.model.example_batch import example_batch, toy_config
from uad.model.losses import dreaming_loss

K, N, C, T = 6, 5, 16, 3


@pytest.fixture(autouse=True)
def one_thread():
    """Small tensors: one thread (two spin against each other on a busy 2-core machine)."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def _decoder(**options) -> DreamingDecoder:
    torch.manual_seed(0)  # the same weights for every option
    return DreamingDecoder(DecoderConfig(heads=2, window=-1, **options), C, T, dream=True)


def _inputs():
    g = torch.Generator().manual_seed(1)
    return (
        torch.randn(2, K, C, generator=g),
        torch.randn(2, K, N, C, generator=g),
        torch.ones(K, N, dtype=torch.bool),
    )


def _head_grads(decoder, loss_fn) -> tuple[dict, torch.Tensor]:
    out = decoder(*_inputs(), None)
    loss = loss_fn(out)
    heads = {
        f"{t}.{h}": getattr(layer, h).proj.weight
        for t, layer in enumerate(decoder.layers)
        for h in ("prior", "posterior")
    }
    grads = torch.autograd.grad(loss, list(heads.values()), allow_unused=True)
    return {k: torch.zeros_like(p) if g is None else g for (k, p), g in zip(heads.items(), grads)}, loss


def test_kl_balancing_keeps_the_value_and_splits_the_gradient_alpha_to_the_prior():
    plain, plain_loss = _head_grads(_decoder(), lambda o: dreaming_loss(o["kl"]))
    for alpha in (0.8, 1.0, 0.0):
        grads, loss = _head_grads(_decoder(kl_balance=alpha), lambda o: dreaming_loss(o["kl"]))
        assert torch.isclose(loss, plain_loss)  # the same KL value
        for t in range(T):
            # layer t's heads: the KL is their only loss here, so the split is exact
            assert torch.allclose(grads[f"{t}.prior"], alpha * plain[f"{t}.prior"], atol=1e-7)
            assert torch.allclose(grads[f"{t}.posterior"], (1 - alpha) * plain[f"{t}.posterior"], atol=1e-7)
    assert plain["0.prior"].abs().sum() > 0 and plain["0.posterior"].abs().sum() > 0


def test_free_nats_per_step_stop_the_gradient_under_the_floor_only():
    decoder = _decoder(free_nats=1.0)
    out = decoder(*_inputs(), None)
    kl_sum = out["kl_sum"]  # (B, T) nats per step
    assert kl_sum.shape == (2, T) and torch.allclose(kl_sum.mean() / (K * C), out["kl"].mean())
    v = kl_sum.detach().flatten().sort().values
    floor = ((v[2] + v[3]) / 2).item()  # half of the six (sample, step) KLs lie under it
    params = list(decoder.parameters())

    def grads(loss):
        return [
            torch.zeros_like(p) if g is None else g
            for p, g in zip(params, torch.autograd.grad(loss, params, retain_graph=True, allow_unused=True))
        ]

    clipped = dreaming_loss(out["kl"], kl_sum, floor, "step", K * C)
    above = kl_sum > floor
    # the same gradient as the plain loss summed over the (sample, step) pairs above the floor alone
    reference = (kl_sum * above).sum() / (kl_sum.numel() * K * C)
    assert 0 < above.sum() < kl_sum.numel()
    for a, b in zip(grads(clipped), grads(reference)):
        assert torch.allclose(a, b, atol=1e-8)
    value = torch.where(above, kl_sum, torch.full_like(kl_sum, floor)).mean() / (K * C)
    assert torch.isclose(clipped, value)
    # floor 0: the plain loss; a floor above every KL: a constant, no gradient anywhere
    assert torch.equal(dreaming_loss(out["kl"], kl_sum, 0.0, "step", K * C), dreaming_loss(out["kl"]))
    high = dreaming_loss(out["kl"], kl_sum, 1e6, "step", K * C)
    assert high.item() == pytest.approx(1e6 / (K * C)) and all(g.abs().sum() == 0 for g in grads(high))


def test_free_nats_summed_clip_each_samples_total_over_the_steps():
    out = _decoder().forward(*_inputs(), None)
    kl_sum = out["kl_sum"]
    totals = kl_sum.sum(1).detach()  # (B,)
    floor = totals.mean().item()  # one sample under, one over (two samples)
    loss = dreaming_loss(out["kl"], kl_sum, floor, "sum", K * C)
    expected = torch.clamp(totals, min=floor).mean() / (K * C * T)
    assert torch.isclose(loss, expected) and (totals < floor).sum() == 1
    grad = torch.autograd.grad(loss, kl_sum)[0]
    under = totals < floor
    assert (grad[under] == 0).all() and (grad[~under] > 0).all()


def test_model_defaults_are_the_plain_kl_and_options_reach_the_loss_terms():
    assert DecoderConfig().kl_balance is None and DecoderConfig().free_nats == 0.0
    torch.manual_seed(0)
    model = UAD(toy_config(decoder={"free_nats": 1e5})).train()
    b = example_batch(batch_size=2, queue=1, image_hw=(64, 112), bev_size=20, seed=0)
    model.config.augment.rotations = []
    _, terms = model.loss(b, model(b))
    k = model.sectors.num_tokens * model.config.channels
    assert terms["drm"].item() == pytest.approx(1e5 / k, rel=1e-6)  # every step under the floor
    assert 0 < terms["drm_kl"] < terms["drm"]  # the KL itself, logged beside the clipped term


@pytest.mark.parametrize(
    ("decoder", "message"),
    [
        ({"kl_balance": 1.5}, "model.decoder.kl_balance=1.5 must be in [0, 1]"),
        ({"free_nats": -1.0}, "model.decoder.free_nats=-1.0 must be >= 0"),
        ({"free_nats_scope": "sector"}, "model.decoder.free_nats_scope='sector' must be one of"),
    ],
)
def test_bad_kl_options_name_the_key(decoder, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        UADConfig.from_dict({"decoder": decoder})
