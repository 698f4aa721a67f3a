# @package _global_
# python train.py experiment=synthetic      (what `make train` runs: CPU, built-in synthetic town)
# The paper's full method at CPU size: all five losses, the direction-aware views, the diamond inputs
# (conf/model/uad_synthetic.yaml), EfficientNet-Lite0 from its packaged ImageNet weights. 600 steps of
# batch 2 (about 10 minutes on 2 cores; max_time is only a guard), then the final weights are
# evaluated on 8 val scenes (320 samples) beside the four non-visual baselines.
defaults:
  - override /data: synthetic
  - override /detector: simulated
  - override /model: uad_synthetic
  - override /trainer: cpu

tags: [synthetic, cpu]
# pretrained trunk: a tenth of the learning rate, as BEVFormer / UniAD
backbone_lr_mult: 0.1
data:
  batch_size: 2
  dataset:
    num_scenes:
      val: 8
trainer:
  max_epochs: 100
  max_steps: 600
  # wall-clock guard for much slower machines (DD:HH:MM:SS); the schedule is sized by max_steps
  max_time: "00:00:15:00"
  # validation runs once, in the final evaluation
  check_val_every_n_epoch: 1000
  log_every_n_steps: 10
optimizer:
  lr: 2.0e-3
scheduler:
  warmup_steps: 50
  # the cosine spans the whole fit (max_steps), so a longer budget is the same recipe stretched
  total_steps: null
callbacks:
  model_checkpoint:
    # no validation during the short fit: keep the last weights
    monitor: null
  visualization:
    every_n_val_batches: 40
