"""Seeded golden outputs per head of the toy model.

Regenerate after an intended change of the model's numerics (and say why in the commit):
    UAD_REGEN_GOLDEN=1 .venv/bin/python -m pytest tests/test_model_golden.py
"""

import os
from pathlib import Path

import torch

from uad.model import UAD
from uad.model.example_batch import example_batch, toy_config

GOLDEN = Path(__file__).parent / "golden" / "model_toy.pt"


def golden_values() -> dict:
    torch.manual_seed(0)
    model = UAD(toy_config())
    batch = example_batch(batch_size=2, queue=2, image_hw=(64, 112), bev_size=20, seed=0)
    with torch.no_grad():
        out = model.eval()(batch)
        values = {k: out[k] for k in ("traj", "objectness", "direction", "kl")}
        model.train()
        train_out = model(batch)
        _, terms = model.loss(batch, train_out)
    values["bev_mean"] = train_out["bev"].mean((2, 3))
    values.update({f"loss_{k}": v for k, v in terms.items()})
    return values


def test_golden_outputs_per_head():
    values = golden_values()
    if os.environ.get("UAD_REGEN_GOLDEN") == "1":
        GOLDEN.parent.mkdir(exist_ok=True)
        torch.save(values, GOLDEN)
    expected = torch.load(GOLDEN, weights_only=True)
    assert set(values) == set(expected)
    for key, value in expected.items():
        assert torch.allclose(values[key], value, rtol=1e-4, atol=1e-4), (key, values[key], value)
