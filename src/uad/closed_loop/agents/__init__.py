"""Closed-loop agents: one interface (`Agent`: the batch in, a plan out), four kinds.

`expert` (privileged, plans from the world), every non-visual baseline of `uad.baselines` by name
(fitted on the train split's planning inputs), and `uad` (a checkpoint). `build_agents` turns the
config's agent list into agents; `all` is the expert, every baseline and, when a checkpoint is
given, UAD.
"""

from __future__ import annotations

from pathlib import Path

from omegaconf import OmegaConf

from uad.closed_loop.agents.base import Agent
from uad.closed_loop.agents.baseline import BaselineAgent
from uad.closed_loop.agents.expert import ExpertAgent
from uad.closed_loop.agents.uad import UADAgent
from uad.closed_loop.stop_release import StopRelease


def agent_names(value, has_checkpoint: bool) -> list[str]:
    """The config's `agent` (a name, a list of names or "all") as a list of names."""
    from uad.baselines import BASELINES, every_baseline

    names = [value] if isinstance(value, str) else list(value)
    if names == ["all"]:
        names = ["expert", *every_baseline(("target_point",))] + (["uad"] if has_checkpoint else [])
    known = ["expert", "uad", *BASELINES]
    unknown = [n for n in names if n not in known]
    if unknown:
        raise ValueError(f"closed loop: unknown agent(s) {unknown}; choose from {known} or 'all'")
    if "uad" in names and not has_checkpoint:
        raise ValueError("closed loop: agent 'uad' needs ckpt_path=<run dir or checkpoint>")
    return names


# the parts of a run's data.dataset that decide its planning inputs (no pixels are rendered)
RUN_DATA_KEYS = (
    "num_scenes",
    "seeds",
    "queue_length",
    "box_range",
    "rig",
    "recovery",
    "driven",
    "target_point",
    "crossers",
)


def _run_data(run_dir) -> dict:
    """The parts of a training run's data.dataset that decide its planning inputs (`RUN_DATA_KEYS`)."""
    config = Path(run_dir) / "config_resolved.yaml"
    if not config.is_file():
        raise FileNotFoundError(f"baselines_fit.run: {config} does not exist (a training run's directory?)")
    data = OmegaConf.to_container(OmegaConf.load(config).data.dataset, resolve=True)
    return {k: data[k] for k in RUN_DATA_KEYS if data.get(k) is not None}


def fit_target_distance(run_dir=None) -> float:
    """The look-ahead of the target points the baselines are fitted on: the run's, else the default."""
    from uad.data.synthetic.target_point import DEFAULT_DISTANCE

    return float(_run_data(run_dir).get("target_point", DEFAULT_DISTANCE) if run_dir else DEFAULT_DISTANCE)


def fit_inputs(split: str = "train", num_scenes: int | None = None, run_dir=None) -> dict:
    """Whole-split planning inputs of the synthetic town (simulation only, no pixels), target points
    at `fit_target_distance(run_dir)` included. With `run_dir` (a training run's directory) the data of
    that run's split instead, recovery drives and driven rounds included: the same samples the run's
    model was fitted on."""
    from uad.data.synthetic import SyntheticTownDataset

    kwargs = {"num_scenes": {split: int(num_scenes)}} if num_scenes else {}
    if run_dir is not None:
        kwargs = _run_data(run_dir)
    kwargs["target_point"] = fit_target_distance(run_dir)
    return SyntheticTownDataset(split=split, **kwargs).planning_inputs()


def build_agents(
    names: list[str],
    ckpt_path: str | None = None,
    seed: int = 0,
    fit=None,
    queue_length: int = 2,
    target_distance: float | None = None,
    uad_model: dict | None = None,
    stop_release: dict | None = None,
):
    """Agents in the given order; `fit` (a dict of planning inputs, or a function returning one) is
    only evaluated when a baseline is asked for; `target_distance` is the look-ahead of its target
    points (default `fit_target_distance()`); `uad_model` holds the inference settings of the uad
    agent's model over its checkpoint's (`UADAgent`'s `model_overrides`), `stop_release` the fields of
    its `StopRelease` (None: the ground-contact stop holds as long as its contact lies on the path)."""
    from uad.baselines import BASELINES, fit_baselines

    wanted = [n for n in names if n in BASELINES]
    fitted = {}
    if wanted:
        inputs = fit() if callable(fit) else fit
        if inputs is None:
            inputs = fit_inputs()
        fitted = fit_baselines(inputs, wanted, seed)
    agents = []
    for name in names:
        if name == "expert":
            agents.append(ExpertAgent())
        elif name == "uad":
            release = StopRelease(**stop_release) if stop_release else None
            agents.append(UADAgent(ckpt_path, queue_length, model_overrides=uad_model, stop_release=release))
        else:
            distance = fit_target_distance() if target_distance is None else target_distance
            agents.append(BaselineAgent(fitted[name], distance))
    return agents


__all__ = ["Agent", "BaselineAgent", "ExpertAgent", "UADAgent", "agent_names", "build_agents", "fit_inputs"]
