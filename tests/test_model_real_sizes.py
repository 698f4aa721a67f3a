"""uad_base and uad_tiny build from their YAML and run one inference forward at their real input size.

Batch 1, queue 1, random weights (`pretrained: none`). To stay inside the CPU test budget uad_base
runs one encoder layer instead of six (identical modules) and two of the six cameras (FRONT, BACK; the
model takes any camera count): the image and BEV sizes are the real ones. The full 6-camera, 6-layer
uad_base forward takes about 80 s on 2 CPU cores (`python -m uad.benchmarks.latency --model uad_base`).
"""

from pathlib import Path

import pytest
import torch
from omegaconf import OmegaConf

from uad.model import UAD
from uad.model.example_batch import example_batch

CONF = Path(__file__).resolve().parents[1] / "conf" / "model"


@pytest.mark.slow
@pytest.mark.parametrize(("name", "layers", "cameras"), [("uad_tiny", None, None), ("uad_base", 1, [0, 3])])
def test_real_size_forward(name, layers, cameras):
    d = OmegaConf.to_container(OmegaConf.load(CONF / f"{name}.yaml"), resolve=True)
    d["backbone"]["pretrained"] = "none"
    if layers is not None:
        d["encoder"]["layers"] = layers
    torch.manual_seed(0)
    model = UAD.from_dict(d).eval()
    batch = example_batch(1, 1, tuple(d["image_size"]), d["bev_size"], d["half_range"])
    if cameras is not None:
        batch["images"], batch["lidar2img"] = (
            batch["images"][:, :, cameras],
            batch["lidar2img"][:, :, cameras],
        )
    with torch.no_grad():
        out = model(batch)
    assert out["traj"].shape == (1, 6, 2) and out["direction"].shape == (1, 6, 3)
    assert out["objectness"].shape == (1, 90)
    assert all(torch.isfinite(v).all() for v in out.values())
