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
# per-command mean-trajectory baseline row (fitted on the train split)
baseline: true
# with true, a checkpoint whose model config differs from the composed one is an error;
# set false to evaluate the checkpoint's own architecture regardless
strict_model_config: true
metrics:
  protocols: [uniad, temavg, bevplanner]
  by_command: true
tags: []
