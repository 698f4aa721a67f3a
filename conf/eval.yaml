# Evaluation entry point: `python eval.py ckpt_path=<ckpt or run dir> [data=...]`.
# Writes metrics.json, tables.md and the objectness PR/ROC figure into its run directory.
defaults:
  - _self_
  - data: synthetic
  - detector: simulated
  - labels: default
  - model: uad_synthetic
  - trainer: default
  - paths: default
  - hydra: default
  - experiment: null
  - debug: null
  - optional local: default

task_name: eval
run_name: ${hydra:runtime.choices.experiment}
seed: 42
ckpt_path: ???
# which split to evaluate
split: val
# non-visual baseline rows scored beside the model (uad.baselines, fitted on the train split's
# non-camera inputs and trajectories, no images); [] for none. The tables compare the model with the
# one that reads its own non-camera inputs (ego_motion_mlp, or ego_state_mlp with ego status)
baseline: [mean_trajectory, constant_velocity, ego_motion_mlp, ego_state_mlp]
# with true, a checkpoint whose model config differs from the composed one is an error;
# set false to evaluate the checkpoint's own architecture regardless
strict_model_config: true
metrics:
  protocols: [uniad, temavg, bevplanner]
  by_command: true
tags: []
