# @package _global_
# python train.py experiment=synthetic      (what `make train` runs: CPU, built-in synthetic town)
# Sized for a 2-core laptop: about 10 minutes of training (bounded by max_steps and max_time),
# then evaluation of the final weights on 4 val scenes (160 samples) beside the mean-trajectory baseline.
defaults:
  - override /data: synthetic
  - override /detector: simulated
  - override /model: uad_synthetic
  - override /trainer: cpu

tags: [synthetic, cpu]
model:
  image_size: [96, 160]
data:
  batch_size: 2
  dataset:
    num_scenes:
      val: 4
trainer:
  max_epochs: 100
  max_steps: 240
  # wall-clock bound of the fit on slow machines (DD:HH:MM:SS)
  max_time: "00:00:10:00"
  # validation runs once, in the final evaluation
  check_val_every_n_epoch: 1000
  log_every_n_steps: 10
optimizer:
  lr: 1.0e-3
scheduler:
  warmup_steps: 20
callbacks:
  model_checkpoint:
    # no validation during the short fit: keep the last weights
    monitor: null
  visualization:
    every_n_val_batches: 40
