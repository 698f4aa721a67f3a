"""Image backbone (timm `features_only`) + FPN neck: multi-scale features per camera.

Weights only ever come from a local file: `checkpoint` if given, else `<weights_dir>/<name>_<pretrained>.pth`
for `pretrained` in imagenet | coco | nuimages. Nothing is downloaded. Frozen stages and `norm_eval`
follow BEVFormer/mmdet: the stem and the first `frozen_stages` stages get no gradient, and BatchNorm
keeps its running statistics while training (batch 1 per GPU makes batch statistics useless).
"""

from __future__ import annotations

import logging
from pathlib import Path

import timm
import torch
import torch.nn.functional as F
from torch import nn

from uad.model.config import BackboneConfig

log = logging.getLogger(__name__)
_PREFIXES = ("module.", "model.", "img_backbone.", "backbone.")


def weights_path(cfg: BackboneConfig) -> Path | None:
    """The local weight file this config asks for (None: random init)."""
    if cfg.checkpoint:
        return Path(cfg.checkpoint)
    if cfg.pretrained == "none":
        return None
    return Path(cfg.weights_dir) / f"{cfg.name}_{cfg.pretrained}.pth"


class Backbone(nn.Module):
    """timm trunk -> FPN; images [B', 3, H, W] -> list of [B', C, h_l, w_l], finest level first."""

    def __init__(self, cfg: BackboneConfig, channels: int):
        super().__init__()
        self.cfg = cfg
        self.body = timm.create_model(
            cfg.name, pretrained=False, features_only=True, out_indices=cfg.out_indices
        )
        path = weights_path(cfg)
        if path is not None:
            self.load_weights(path)
        in_channels = self.body.feature_info.channels()
        self.lateral = nn.ModuleList(nn.Conv2d(c, channels, 1) for c in in_channels)
        self.output = nn.ModuleList(nn.Conv2d(channels, channels, 3, padding=1) for _ in in_channels)
        self._freeze_stages()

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

    def _param_stages(self) -> dict[str, int]:
        """Stage of every trunk parameter: 0 = stem / first feature level, i = the i-th feature level.

        Parameters are visited in registration order; one that belongs to no feature module (the stem)
        takes the stage of the last boundary seen, so it is frozen with the stage it feeds.
        """
        bounds = [m["module"] for m in self.body.feature_info.info]
        prefixes = [(m + ".", m.replace(".", "_") + ".") for m in bounds]
        stages, current = {}, 0
        for name, _ in self.body.named_parameters():
            for i, (dotted, flat) in enumerate(prefixes):
                if name.startswith(dotted) or name.startswith(flat):
                    current = i
                    break
            stages[name] = current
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
        feats = self.body(images)
        lat = [conv(f) for conv, f in zip(self.lateral, feats)]
        for i in range(len(lat) - 1, 0, -1):  # top-down pathway
            lat[i - 1] = lat[i - 1] + F.interpolate(lat[i], size=lat[i - 1].shape[-2:], mode="nearest")
        return [conv(x) for conv, x in zip(self.output, lat)]
