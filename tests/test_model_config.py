"""Model configs: the three YAMLs build, bad values fail naming the key, weights only from local files."""

from pathlib import Path

import pytest
import timm
import torch
from omegaconf import OmegaConf

from uad.model import UADConfig
from uad.model.backbone import Backbone, weights_path
from uad.model.config import BackboneConfig

CONF = Path(__file__).resolve().parents[1] / "conf" / "model"


@pytest.mark.parametrize("name", ["uad_base", "uad_tiny", "uad_synthetic"])
def test_yaml_configs_match_the_dataclass(name):
    d = OmegaConf.to_container(OmegaConf.load(CONF / f"{name}.yaml"), resolve=True)
    cfg = UADConfig.from_dict(d)
    assert cfg.to_dict() == UADConfig.from_dict(cfg.to_dict()).to_dict()
    # keys the label/data configs and the ablations address
    for key in (
        "bev_size",
        "half_range",
        "angular",
        "theta",
        "delta",
        "use_ego_status",
        "compile",
        "channels_last",
    ):
        assert key in d
    assert set(d["loss"]) == {"spat", "drm", "imi", "dir", "cons"}
    assert {"window", "circular_update"} <= set(d["decoder"])
    assert {"name", "pretrained", "checkpoint", "weights_dir"} <= set(d["backbone"])
    assert d["loss"] == {"spat": 2.0, "drm": 0.1, "imi": 1.0, "dir": 2.0, "cons": 1.0}
    assert d["augment"]["rotations"] == [90, 180, 270] and d["delta"] == 1.2
    # the paper's rows: uad_base / uad_tiny read ego status through the CAN bus only (default rows); the
    # CPU model is the diamond setting chosen on val (README "Non-camera inputs")
    expected_setting = {"uad_base": "paper", "uad_tiny": "paper", "uad_synthetic": "ego"}[name]
    assert cfg.input_setting() == expected_setting


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ({"theta": 7.0}, "theta=7.0 degrees must divide 360"),
        ({"bev_size": [50, 40]}, "must be square"),
        ({"backbone": {"name": "resnet_does_not_exist"}}, "'resnet_does_not_exist' is not a timm model"),
        ({"backbone": {"pretrained": "kitti"}}, "pretrained='kitti' must be one of"),
        ({"decoder": {"window": -2}}, "window=-2 must be >= -1"),
        ({"augment": {"rotations": [45]}}, "multiples of 90 degrees"),
        ({"augment": {"rotations": [0]}}, "identity view"),
        ({"image_size": [0, 224]}, "image_size=[0, 224]"),
        ({"loss": {"spat": -1.0}}, "model.loss.spat=-1.0"),
        ({"channels": 30}, "divisible by"),
        ({"bev_sise": 50}, "unknown config keys ['bev_sise']"),
        ({"decoder": {"windw": 1}}, "model.decoder: unknown config keys ['windw']"),
    ],
)
def test_bad_values_name_the_key(override, message):
    with pytest.raises(ValueError) as err:
        UADConfig.from_dict(override)
    assert message in str(err.value)


def test_missing_weight_file_names_the_path(tmp_path):
    cfg = BackboneConfig(name="resnet18", pretrained="imagenet", weights_dir=str(tmp_path))
    assert weights_path(cfg) == tmp_path / "resnet18_imagenet.pth"
    with pytest.raises(FileNotFoundError, match="resnet18_imagenet.pth"):
        Backbone(cfg, 16)


def test_weights_load_from_a_local_checkpoint_with_prefix(tmp_path):
    ref = timm.create_model("resnet18", pretrained=False)
    path = tmp_path / "r18.pth"
    torch.save({"state_dict": {f"backbone.{k}": v for k, v in ref.state_dict().items()}}, path)
    backbone = Backbone(BackboneConfig(name="resnet18", checkpoint=str(path)), 16)
    assert torch.equal(
        backbone.body.state_dict()["layer3.0.conv1.weight"], ref.state_dict()["layer3.0.conv1.weight"]
    )
    torch.save({"unrelated": torch.zeros(1)}, path)
    with pytest.raises(ValueError, match="no tensor matches"):
        Backbone(BackboneConfig(name="resnet18", checkpoint=str(path)), 16)


def test_frozen_stages_and_norm_eval():
    backbone = Backbone(BackboneConfig(name="resnet18", frozen_stages=1, norm_eval=True), 16).train()
    grads = {n: p.requires_grad for n, p in backbone.body.named_parameters()}
    assert not grads["conv1.weight"] and not grads["layer1.0.conv1.weight"] and grads["layer2.0.conv1.weight"]
    assert not backbone.body.bn1.training and backbone.training
    feats = backbone(torch.randn(2, 3, 64, 96))
    assert [f.shape[1:] for f in feats] == [(16, 8, 12), (16, 4, 6), (16, 2, 3)]
