# @package _global_
# python train.py experiment=uad_base trainer=ddp trainer.devices=8 data.dataset.root=/data/nuscenes
# The paper's main model: ResNet-101, 1600x900, BEV 200x200, theta 4 deg, 24 epochs, batch 1 per GPU,
# ROIs from the GroundingDINO cache (scripts/pseudo_labels.py data=nuscenes detector=grounding_dino).
defaults:
  - override /data: nuscenes
  - override /detector: cached
  - override /model: uad_base
  - override /trainer: gpu

tags: [nuscenes, uad_base]
data:
  batch_size: 1
  dataset:
    queue_length: 3
trainer:
  max_epochs: 24
  precision: 32-true
