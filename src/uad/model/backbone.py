"""Image backbone (timm `features_only`) + FPN neck: multi-scale features per camera.

Weights only ever come from a local file: `checkpoint` if given, else `<weights_dir>/<name>_<pretrained>.pth`
for `pretrained` in imagenet | coco | nuimages. Nothing is downloaded. One exception reads a file that a
pip package installed: `name=efficientnet_lite0 pretrained=imagenet` (the `pretrained` extra; see
`uad.model.pretrained_weights`), which builds timm's TF-ported `tf_efficientnet_lite0` and loads every one
of its trunk tensors or fails. Frozen stages and `norm_eval` follow BEVFormer/mmdet: the stem and the first
`frozen_stages` stages get no gradient, and BatchNorm keeps its running statistics while training (batch 1
per GPU makes batch statistics useless).

Input normalisation: batches arrive normalised with ImageNet mean/std (`uad.data.batch.IMAGE_MEAN/STD`).
Where the architecture's weights were trained with another one (timm's `pretrained_cfg`: mean = std = 0.5,
i.e. pixels in [-1, 1], for the TF EfficientNets), `forward` first applies the fixed affine that maps one
to the other (non-persistent buffers `input_scale`, `input_shift`, so checkpoints do not change). It
follows the architecture, not the weight source, so Lite0 from scratch and Lite0 from ImageNet see the
same input; ResNets and the other ImageNet-normalised models get no affine at all.
"""

from __future__ import annotations

import logging
from pathlib import Path

import timm
import torch
import torch.nn.functional as F
from torch import nn

from uad.data.batch import IMAGE_MEAN, IMAGE_STD
from uad.model.config import BackboneConfig
from uad.model.pretrained_weights import (
    input_affine,
    is_packaged,
    packaged_file,
    packaged_state_dict,
    timm_arch,
)
from uad.model.trunk_cache import TrunkCache

log = logging.getLogger(__name__)
_PREFIXES = ("module.", "model.", "img_backbone.", "backbone.")


def weights_path(cfg: BackboneConfig) -> Path | None:
    """The local weight file this config asks for (None: random init)."""
    if cfg.checkpoint:
        return Path(cfg.checkpoint)
    if cfg.pretrained == "none":
        return None
    if is_packaged(cfg.name, cfg.pretrained):
        return packaged_file(cfg.name, cfg.pretrained)
    return Path(cfg.weights_dir) / f"{cfg.name}_{cfg.pretrained}.pth"


class Backbone(nn.Module):
    """timm trunk -> FPN; images [B', 3, H, W] -> list of [B', C, h_l, w_l], finest level first."""

    def __init__(self, cfg: BackboneConfig, channels: int):
        super().__init__()
        self.cfg = cfg
        self.body = timm.create_model(
            timm_arch(cfg.name), pretrained=False, features_only=True, out_indices=cfg.out_indices
        )
        if not cfg.checkpoint and is_packaged(cfg.name, cfg.pretrained):
            self.load_packaged()
        elif (path := weights_path(cfg)) is not None:
            self.load_weights(path)
        pcfg = getattr(self.body, "pretrained_cfg", None) or {}
        affine = input_affine(IMAGE_MEAN, IMAGE_STD, pcfg.get("mean", IMAGE_MEAN), pcfg.get("std", IMAGE_STD))
        self.register_buffer("input_scale", None if affine is None else affine[0], persistent=False)
        self.register_buffer("input_shift", None if affine is None else affine[1], persistent=False)
        in_channels = self.body.feature_info.channels()
        self.lateral = nn.ModuleList(nn.Conv2d(c, channels, 1) for c in in_channels)
        self.output = nn.ModuleList(nn.Conv2d(channels, channels, 3, padding=1) for _ in in_channels)
        self._freeze_stages()
        self.trunk_cache = TrunkCache(cfg.trunk_cache) if cfg.trunk_cache else None
        last = len(self.body.feature_info.info) - 1
        if self.trunk_cache is not None and any(p.requires_grad for p in self.body.parameters()):
            raise ValueError(
                f"model.backbone.trunk_cache={cfg.trunk_cache} caches a fixed trunk, but frozen_stages="
                f"{cfg.frozen_stages} leaves stages of {cfg.name} trainable: set frozen_stages={last}"
            )

    def load_weights(self, path: Path) -> None:
        if not path.is_file():
            raise FileNotFoundError(
                f"backbone weights not found: {path} (model.backbone.checkpoint / pretrained="
                f"{self.cfg.pretrained!r} under weights_dir={self.cfg.weights_dir!r}); weights are never downloaded"
            )
        state = torch.load(path, map_location="cpu", weights_only=True)
        for key in ("state_dict", "model"):
            if isinstance(state, dict) and isinstance(state.get(key), dict):
                state = state[key]
        clean = {}
        for k, v in state.items():
            for prefix in _PREFIXES:
                k = k.removeprefix(prefix)
            clean[k] = v
        own = self.body.state_dict()
        matched = {k: v for k, v in clean.items() if k in own and own[k].shape == v.shape}
        if not matched:
            raise ValueError(f"backbone weights {path}: no tensor matches timm model {self.cfg.name!r}")
        missing = sorted(set(own) - set(matched))
        self.body.load_state_dict(matched, strict=False)
        log.info("loaded %d backbone tensors from %s (%d missing)", len(matched), path, len(missing))

    def load_packaged(self) -> None:
        """The pip-packaged weights of `name` (converted to timm's naming); every trunk tensor must load."""
        state, path = packaged_state_dict(self.cfg.name, self.cfg.pretrained)
        own = self.body.state_dict()
        missing = [k for k in own if k not in state and not k.endswith("num_batches_tracked")]
        if missing:
            raise ValueError(f"backbone weights {path}: no tensor for {missing[:5]} ({len(missing)} missing)")
        loaded = {k: v for k, v in state.items() if k in own}
        self.body.load_state_dict(loaded, strict=False)
        log.info(
            "loaded %d %s %s backbone tensors from %s", len(loaded), self.cfg.name, self.cfg.pretrained, path
        )

    def _param_stages(self) -> dict[str, int]:
        """Stage of every trunk parameter: 0 = stem / first feature level, i = the i-th feature level.

        A parameter inside feature module i is stage i. One outside every feature module takes the
        stage of the first feature module registered after it, the level it feeds: ResNet's stem
        (conv1, bn1 before `act1`) is stage 0, and EfficientNet's `blocks.3`, which sits between the
        stride-8 (`blocks.2`) and stride-16 (`blocks.4`) outputs, is stage 3 with `blocks.4`.
        """
        bounds = [m["module"] for m in self.body.feature_info.info]
        prefixes = [(m + ".", m.replace(".", "_") + ".") for m in bounds]
        order = {name: i for i, (name, _) in enumerate(self.body.named_modules())}
        bound_pos = [order.get(m, order.get(m.replace(".", "_"), -1)) for m in bounds]
        stages = {}
        for name, _ in self.body.named_parameters():
            inside = [i for i, (dotted, flat) in enumerate(prefixes) if name.startswith((dotted, flat))]
            if inside:
                stages[name] = inside[0]
                continue
            pos = order[name.rsplit(".", 1)[0]] if "." in name else -1
            stages[name] = next((i for i, b in enumerate(bound_pos) if b > pos), len(bounds) - 1)
        return stages

    def _freeze_stages(self) -> None:
        if self.cfg.frozen_stages < 0:
            return
        stages = self._param_stages()
        for name, p in self.body.named_parameters():
            if stages[name] <= self.cfg.frozen_stages:
                p.requires_grad_(False)

    def train(self, mode: bool = True) -> Backbone:
        super().train(mode)
        if mode and self.cfg.norm_eval:
            for m in self.body.modules():
                if isinstance(m, nn.modules.batchnorm._BatchNorm):
                    m.eval()
        return self

    def forward(self, images: torch.Tensor) -> list[torch.Tensor]:
        if self.input_scale is not None:  # ImageNet normalisation -> the one the weights were trained with
            images = images * self.input_scale + self.input_shift
        feats = self.body(images) if self.trunk_cache is None else self.trunk_cache(self.body, images)
        lat = [conv(f) for conv, f in zip(self.lateral, feats)]
        for i in range(len(lat) - 1, 0, -1):  # top-down pathway
            lat[i - 1] = lat[i - 1] + F.interpolate(lat[i], size=lat[i - 1].shape[-2:], mode="nearest")
        return [conv(x) for conv, x in zip(self.output, lat)]
