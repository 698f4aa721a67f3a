"""The UAD model (DESIGN.md §6): one component per file, tied together in `uad.model.uad.UAD`."""

from uad.model.config import (
    AugmentConfig,
    BackboneConfig,
    DecoderConfig,
    EncoderConfig,
    LossConfig,
    PerceptionConfig,
    PlannerConfig,
    UADConfig,
)
from uad.model.uad import TERMS, UAD

__all__ = [
    "TERMS",
    "UAD",
    "AugmentConfig",
    "BackboneConfig",
    "DecoderConfig",
    "EncoderConfig",
    "LossConfig",
    "PerceptionConfig",
    "PlannerConfig",
    "UADConfig",
]
