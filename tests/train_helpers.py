"""Compose the real train/eval configs at toy size, in-process (Hydra compose API) or as a subprocess."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

from hydra import compose, initialize_config_dir
from hydra.core.global_hydra import GlobalHydra
from hydra.core.hydra_config import HydraConfig
from omegaconf import OmegaConf, open_dict

from uad import CONFIG_DIR

REPO = Path(CONFIG_DIR).parent

# a model and data small enough for a 2-core CI machine; every code path of the real ones
TINY = [
    "model.image_size=[64,112]",
    "model.bev_size=16",
    "model.channels=32",
    "model.backbone.name=mobilenetv3_small_050",
    "model.backbone.pretrained=none",  # random init: no weight file for the toy trunk
    "model.theta=30",
    "model.encoder.ffn_dim=64",
    "model.perception.ffn_dim=64",
    # the direction-aware views (also on in experiment=synthetic), kept explicit for the toy runs
    "model.augment.rotations=[90,180,270]",
    "data.dataset.num_scenes.train=1",
    "data.dataset.num_scenes.val=1",
    "data.dataset.num_scenes.test=1",
    "data.batch_size=2",
    "data.num_workers=0",
    "trainer.limit_train_batches=2",
    "trainer.limit_val_batches=2",
    "trainer.limit_test_batches=2",
    "trainer.max_epochs=1",
    "trainer.enable_progress_bar=false",
    "trainer.log_every_n_steps=1",
    "callbacks.rich_progress_bar=null",
    "callbacks.visualization.every_n_val_batches=1",
    "callbacks.visualization.max_figures_per_epoch=1",
    "scheduler.warmup_steps=1",
]


def compose_cfg(config_name: str, overrides: list[str], output_dir: Path):
    """The composed config with Hydra's runtime set up as `@hydra.main` would, writing to output_dir."""
    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=CONFIG_DIR, version_base="1.3"):
        cfg = compose(config_name, overrides=overrides, return_hydra_config=True)
    with open_dict(cfg):
        cfg.hydra.runtime.output_dir = str(output_dir)
        cfg.hydra.job.num = 0
        cfg.paths.log_dir = str(output_dir.parent / "logs")
    HydraConfig().set_config(cfg)
    return cfg


def run_script(args: list[str], cwd: Path, timeout: int = 600, env: dict | None = None):
    """Run `python <script> args` from the repo like a user would; returns the CompletedProcess."""
    full_env = {**os.environ, "PYTHONUNBUFFERED": "1", **(env or {})}
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, env=full_env, capture_output=True, text=True, timeout=timeout
    )


# the same toy size for eval.py, which has no callbacks or scheduler
TINY_EVAL = [o for o in TINY if not o.startswith(("callbacks.", "scheduler."))]


def tiny_checkpoint(path) -> str:
    """A real (untrained) UAD checkpoint at toy size (the model part of TINY), saved as training saves it."""
    import torch

    from uad.lit import UADLitModule

    GlobalHydra.instance().clear()
    with initialize_config_dir(config_dir=CONFIG_DIR, version_base="1.3"):
        cfg = compose("train", overrides=[o for o in TINY if o.startswith("model.")])
    model = OmegaConf.to_container(cfg.model, resolve=True)
    torch.manual_seed(0)
    lit = UADLitModule(model=model)
    torch.save({"hyper_parameters": {"model": model}, "state_dict": lit.state_dict()}, path)
    return str(path)
