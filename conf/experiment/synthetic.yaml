# @package _global_
# python train.py experiment=synthetic      (what `make train` runs: CPU, built-in synthetic town)
defaults:
  - override /data: synthetic
  - override /detector: simulated
  - override /model: uad_synthetic
  - override /trainer: cpu

tags: [synthetic, cpu]
trainer:
  max_epochs: 3
  log_every_n_steps: 10
optimizer:
  lr: 1.0e-3
scheduler:
  warmup_steps: 50
callbacks:
  visualization:
    every_n_val_batches: 40
