"""A UAD checkpoint as a closed-loop agent: loaded as eval.py loads it, queue as in training.

The checkpoint stores its model config (`hyper_parameters.model`), so the architecture, the image
size and whether it reads ego status come from the checkpoint, not from the command line. The queue
length and the camera rig are the data config of the run that trained it (`config_resolved.yaml` next
to its checkpoints folder) when that file exists, else `queue_length` and the nuScenes rig. `device`
is where the model runs (the town uses the CPU; the CARLA agent a GPU when it has one).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch
from omegaconf import OmegaConf

from uad.checkpoint import INFERENCE_KEYS, flatten, load_checkpoint, resolve_ckpt_path, run_dir_of
from uad.closed_loop.agents.base import Agent
from uad.closed_loop.stop_release import StopRelease
from uad.data.batch import EGO_STATUS_FIELDS, MODEL_INPUT_KEYS, model_inputs
from uad.model.trunk_cache import TrunkCache


def training_run_value(ckpt_path: str, key: str, default):
    """The config value at dotted `key` of the run that trained the checkpoint (its
    config_resolved.yaml), or `default` where the file or the key is missing."""
    config = run_dir_of(ckpt_path) / "config_resolved.yaml"
    if not config.is_file():
        return default
    value = OmegaConf.select(OmegaConf.load(config), key)
    return default if value is None else value


def run_model_and_data(run_dir: Path, stage: str) -> tuple:
    """A train.py run directory -> (its last checkpoint's model, loaded as the agent loads it, in eval
    mode; its data module from config_resolved.yaml, set up for `stage`): what the diagnostic scripts
    run a checkpoint over."""
    from hydra.utils import instantiate

    config = Path(run_dir) / "config_resolved.yaml"
    if not config.is_file():
        raise FileNotFoundError(f"{run_dir}: no config_resolved.yaml (not a train.py run directory?)")
    datamodule = instantiate(OmegaConf.load(config).data)
    datamodule.setup(stage)
    return UADAgent(str(run_dir)).model, datamodule


def training_data_value(ckpt_path: str, key: str, default):
    """`data.dataset.<key>` of the run that trained the checkpoint, or `default`."""
    return training_run_value(ckpt_path, f"data.dataset.{key}", default)


def with_inference_settings(model_cfg: dict, overrides: dict, ckpt_path: str) -> dict:
    """The checkpoint's model config with `overrides` (nested, as closed_loop.yaml's `uad_model`) set;
    only settings no weight depends on (`INFERENCE_KEYS`) may change, e.g. the ground-contact stop."""
    flat = flatten(overrides)
    refused = sorted(k for k in flat if k not in INFERENCE_KEYS)
    if refused:
        raise ValueError(
            f"uad_model: {refused} would change the architecture of checkpoint {ckpt_path}; "
            f"only inference settings can be set: {list(INFERENCE_KEYS)}"
        )
    out = {k: dict(v) if isinstance(v, dict) else v for k, v in model_cfg.items()}
    for key, value in flat.items():
        section, name = key.split(".")
        out[section] = {**out.get(section, {}), name: value}
    return out


AGENT_TRUNK_CACHE = 64  # images: a few ticks of any rig's cameras


class UADAgent(Agent):
    name, title, reads = "uad", "UAD (ours)", MODEL_INPUT_KEYS

    def __init__(
        self,
        ckpt_path: str,
        queue_length: int = 2,
        title: str | None = None,
        device: str = "cpu",
        model_overrides: dict | None = None,
        stop_release: StopRelease | None = None,
    ):
        from uad.model import UAD

        ckpt_path = resolve_ckpt_path(str(ckpt_path), "logs", "train", "**")  # a run dir -> its last.ckpt
        checkpoint = load_checkpoint(ckpt_path)
        try:
            model_cfg = checkpoint["hyper_parameters"]["model"]
        except KeyError as err:
            raise KeyError(
                f"checkpoint {ckpt_path} has no hyper_parameters.model (not a uad checkpoint?)"
            ) from err
        model_cfg = {**model_cfg, "backbone": {**model_cfg.get("backbone", {}), "trunk_cache": 0}}
        model_cfg = with_inference_settings(model_cfg, model_overrides or {}, ckpt_path)
        self.model = UAD.from_dict(model_cfg).eval()
        state = {k[len("model.") :]: v for k, v in checkpoint["state_dict"].items() if k.startswith("model.")}
        if not state:
            raise KeyError(f"checkpoint {ckpt_path}: state_dict has no 'model.*' weights")
        self.model.load_state_dict(state)
        self.device = torch.device(device)
        self.model.to(self.device)
        size = self.model.config.image_size
        if size is None:
            raise ValueError(
                f"checkpoint {ckpt_path}: model.image_size is null; closed loop needs the camera size"
            )
        self.image_size = (int(size[0]), int(size[1]))
        self.queue_length = int(training_data_value(ckpt_path, "queue_length", queue_length))
        rig = training_data_value(ckpt_path, "rig", "nuscenes")
        self.rig = OmegaConf.to_container(rig) if OmegaConf.is_config(rig) else rig
        # a history frame is the previous tick's current frame: in eval mode any trunk is a fixed
        # function, so a cache of the last ticks' images (uad.model.trunk_cache) saves its second pass
        self.model.backbone.trunk_cache = TrunkCache(AGENT_TRUNK_CACHE)
        if self.model.config.use_target_point:
            distance = training_data_value(ckpt_path, "target_point", None)
            if distance is None:
                raise ValueError(
                    f"checkpoint {ckpt_path}: model.use_target_point=true but its run's "
                    "config_resolved.yaml has no data.dataset.target_point (the look-ahead it trained with)"
                )
            self.target_distance = float(distance)
        self.ckpt_path = str(Path(ckpt_path))
        self.title = title or self.title
        self.stop_release = stop_release  # the ground-contact stop gives way after holding the car long

    def reset(self, world=None) -> None:
        if self.stop_release is not None:
            self.stop_release.reset()

    def plan(self, batch: dict) -> np.ndarray:
        with torch.no_grad():
            out = self.model({k: v.to(self.device) for k, v in model_inputs(batch).items()})
        plan = out["traj"][0].cpu().double().numpy()
        if self.stop_release is None or "traj_unstopped" not in out:
            return plan
        speed = float(batch["ego_status"][0, EGO_STATUS_FIELDS.index("speed")])
        return self.stop_release.choose(plan, out["traj_unstopped"][0].cpu().double().numpy(), speed)
