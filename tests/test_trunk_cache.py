"""The frozen-trunk feature cache (uad.model.trunk_cache): same outputs, fewer trunk passes, clear errors."""

import pytest
import torch

from uad.model.backbone import Backbone
from uad.model.config import BackboneConfig


def backbone(cache: int) -> Backbone:
    torch.manual_seed(0)
    cfg = BackboneConfig(name="mobilenetv3_small_050", frozen_stages=4, trunk_cache=cache)
    return Backbone(cfg, 16).train()


def test_cached_trunk_gives_the_same_features_and_computes_each_image_once():
    plain, cached = backbone(0), backbone(8)
    cached.load_state_dict(plain.state_dict())
    images = torch.randn(4, 3, 64, 112)
    for batch in (images[:3], images[1:], images[[3, 0]]):  # overlapping batches
        for a, b in zip(plain(batch), cached(batch)):
            torch.testing.assert_close(a, b, rtol=1e-5, atol=1e-6)
    cache = cached.trunk_cache
    assert cache.misses == 4 and cache.hits == 2 + 2  # each distinct image went through the trunk once
    # the neck still trains: gradients reach the lateral convs, not the frozen trunk
    sum(f.sum() for f in cached(images)).backward()
    assert cached.lateral[0].weight.grad is not None
    assert all(p.grad is None for p in cached.body.parameters())


def test_cache_keeps_at_most_its_capacity():
    cached = backbone(2)
    cached(torch.randn(5, 3, 64, 112))
    assert len(cached.trunk_cache.store) == 2


def test_trunk_cache_needs_a_frozen_trunk():
    with pytest.raises(
        ValueError, match="leaves stages of mobilenetv3_small_050 trainable: set frozen_stages=4"
    ):
        Backbone(BackboneConfig(name="mobilenetv3_small_050", frozen_stages=2, trunk_cache=10), 16)
    with pytest.raises(ValueError, match="norm_eval=true"):
        BackboneConfig(name="mobilenetv3_small_050", frozen_stages=4, norm_eval=False, trunk_cache=10)
