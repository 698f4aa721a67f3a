# Training entry point: `python train.py [experiment=...] [overrides]`.
# Composes data, labels, model, optimiser, trainer, loggers and callbacks; fits; then evaluates the
# best checkpoint on the val split and prints the paper-layout metric tables.
defaults:
  - _self_
  - data: synthetic
  - detector: simulated
  - labels: default
  - model: uad_synthetic
  - optimizer: adamw
  - scheduler: warmup_cosine
  - trainer: default
  - logger: tensorboard
  - callbacks: default
  - paths: default
  - hydra: default
  - experiment: null
  - ablation: null
  - debug: null
  - optional local: default

task_name: train
# a short name for this configuration; run directories are grouped by it
run_name: ${hydra:runtime.choices.experiment}
seed: 42
# null | a checkpoint path | a run directory | "last" (newest last.ckpt of this run_name)
ckpt_path: null
# null | a checkpoint or run directory whose model weights start the fit (fresh optimiser and schedule:
# fine-tuning, as each on-policy aggregation round does); ckpt_path (resume) wins when both are set
init_from: null
# evaluate the best checkpoint on the val split after fitting
evaluate: true
# then drive it in the synthetic town (uad.closed_loop, docs/closed_loop.md): false | true (the default
# routes of conf/closed_loop.yaml) | a route set's name; logs closed_loop/* (driving score, route
# completion, ...). The table with the expert and the baselines: scripts/closed_loop.py ckpt_path=<run dir>
closed_loop: false
# settings chosen after the fit that act only when the checkpoint drives (uad.closed_loop.drive_settings):
# written to <run dir>/drive.yaml, which scripts/closed_loop.py ckpt_path=<run dir> reads. Never part of
# the fit or of its open-loop evaluation (and not of the run-reuse fingerprint)
drive:
  stop_calibration: null    # a share: the ground-contact stop's threshold cutting it of the val plans inside 1 s
  calibration_batches: 80   # val batches the calibration reads
  stop_release: null        # {hold_ticks, creep_ticks}: the stop's release (uad.closed_loop.stop_release)
# non-visual baseline rows scored beside the model (uad.baselines, fitted on the train split's
# non-camera inputs and trajectories, no images); [] for none. The tables compare the model with the
# one that reads its own non-camera inputs (ego_motion_mlp, or ego_state_mlp with ego status)
baseline: [mean_trajectory, constant_velocity, ego_motion_mlp, ego_state_mlp]
# reuse a finished run whose resolved config and seed equal this job's (uad.run_reuse): the job copies
# its results and trains nothing. On in every ablation table (conf/ablation/base/full_method.yaml)
reuse:
  enabled: false
  index_dir: ${paths.log_dir}/run_index   # one <fingerprint>.json per finished run
  same_code: false                        # true: the twin must also come from the same git commit
  same_machine: true                      # the twin must come from this CPU model (runs differ across CPUs)
# ratio of the backbone's learning rate to the rest (BEVFormer / UniAD: 0.1)
backbone_lr_mult: 0.1
# open-loop metric protocols computed during validation and evaluation
metrics:
  protocols: [uniad, temavg, bevplanner]
  by_command: true
tags: []
